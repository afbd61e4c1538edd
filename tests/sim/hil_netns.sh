#!/usr/bin/env bash
# `ramp-sim hil --target-*` drives a ramp on another computer: two network
# namespaces joined by a veth link stand for the robot computer and the bench
# computer. ramp runs in one (the config ramp-sim wrote for it), ramp-sim in
# the other; the LiDAR packets cross the link to ramp's port, DDS goes over
# it through a Cyclone configuration per side (that interface, unicast to
# the other side), the drives are the seqpacket transport at a path both
# see (a UNIX socket lives in the file system, not in a network namespace;
# SocketCAN: this kernel has no AF_CAN). One gentle10 trial (~10 s): the
# robot must come up, take the goal and drive.
#   hil_netns.sh RAMP_SIM RAMP SOURCE_DIR
# Exit 77 (skipped) where namespaces cannot be made (no root, no ip).
set -euo pipefail
sim=$1 ramp=$2 src=$3
tag=$$
robot_ns=ramp-robot-$tag bench_ns=ramp-bench-$tag
robot_if=vr$tag bench_if=vb$tag
robot_ip=10.231.$((tag % 250)).1 bench_ip=10.231.$((tag % 250)).2
work=$(mktemp -d)
ramp_pid=
cleanup() {
  [ -n "$ramp_pid" ] && kill -INT "$ramp_pid" 2>/dev/null && wait "$ramp_pid" 2>/dev/null || true
  ip netns del "$robot_ns" 2>/dev/null || true
  ip netns del "$bench_ns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

if ! command -v ip >/dev/null || ! ip netns add "$robot_ns" 2>/dev/null; then
  echo "SKIP: cannot make a network namespace here (needs root and iproute2)"
  exit 77
fi
ip netns add "$bench_ns"
ip link add "$robot_if" type veth peer name "$bench_if"
ip link set "$robot_if" netns "$robot_ns"
ip link set "$bench_if" netns "$bench_ns"
ip -n "$robot_ns" addr add "$robot_ip/24" dev "$robot_if"
ip -n "$bench_ns" addr add "$bench_ip/24" dev "$bench_if"
for ns in "$robot_ns" "$bench_ns"; do ip -n "$ns" link set lo up; done
ip -n "$robot_ns" link set "$robot_if" up
ip -n "$bench_ns" link set "$bench_if" up

# Cyclone on the veth link only, unicast to the other side.
cyclone() {  # interface peer-address
  cat <<EOF
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <General><Interfaces><NetworkInterface name="$1"/></Interfaces>
    <AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
    <Peers><Peer address="$2"/></Peers></Discovery>
</Domain></CycloneDDS>
EOF
}
cyclone "$robot_if" "$bench_ip" > "$work/robot.xml"
cyclone "$bench_if" "$robot_ip" > "$work/bench.xml"

port=$((30000 + tag % 20000))
ip netns exec "$bench_ns" "$sim" hil --scenario "$src/config/scenarios/gentle10.yaml" --seed 1 \
  --no-sil --out "$work/out" --target-lidar "$robot_ip:$port" \
  --target-can-socket "$work/can.sock" --target-dds "$work/bench.xml" \
  > "$work/sim.txt" 2>&1 &
sim_pid=$!
# The bench writes the robot's config, then waits for the robot.
for _ in $(seq 600); do
  [ -s "$work/out/ramp.yaml" ] && break
  kill -0 "$sim_pid" 2>/dev/null || break
  sleep 0.1
done
if [ ! -s "$work/out/ramp.yaml" ]; then
  cat "$work/sim.txt"
  echo "FAIL: ramp-sim wrote no robot config"
  exit 1
fi
ip netns exec "$robot_ns" env CYCLONEDDS_URI="file://$work/robot.xml" \
  "$ramp" run --config "$work/out/ramp.yaml" --status-period-s 5 > "$work/ramp.txt" 2>&1 &
ramp_pid=$!
rc=0
wait "$sim_pid" || rc=$?
grep -v '^t ' "$work/sim.txt"
fail() {
  echo "FAIL: $1"
  echo "--- the robot's output (last lines)"
  tail -20 "$work/ramp.txt"
  exit 1
}
[ "$rc" -eq 0 ] || fail "ramp-sim exit $rc (the robot never came up?)"
grep -q "robot ready" "$work/sim.txt" || fail "the robot never came up"
# Packets crossed the link from the bench's address to the robot's port.
grep -q "allowed_sources:.*$bench_ip" "$work/out/ramp.yaml" || fail "allowlist without $bench_ip"
line=$(grep '^HIL gentle10' "$work/sim.txt") || fail "no trial line"
max=$(sed -n 's/.* max \([0-9.]*\) m\/s.*/\1/p' <<<"$line")
awk -v m="$max" 'BEGIN { exit !(m > 1.0) }' || fail "the robot did not drive (max $max m/s)"
grep -q "LiDAR packets sent (0 failed)" "$work/sim.txt" || fail "LiDAR packets failed"
echo "OK: ramp in $robot_ns driven from $bench_ns over $robot_if: $line"
