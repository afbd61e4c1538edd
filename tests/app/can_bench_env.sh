# Sourced by the CAN end-to-end scripts: a work directory, a bench config
# (sim.yaml with the seqpacket CAN transport in it, wheels off the ground, no
# DDS) and the clean-up of the processes they start.
#   source can_bench_env.sh SOURCE_DIR SHARED_DIR [extra sed -e expressions...]
src=$1 shared=$2
shift 2
pcap=$shared/data/lidar/nebula_vlp16_from_db3.pcap
[ -f "$pcap" ] || { echo "SKIP: $pcap absent (../shared/data)"; exit 77; }
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
sed -e "s|transport: socketcan|transport: seqpacket|" \
    -e "s|socket_path: /tmp/ramp-can.sock|socket_path: $work/can.sock|" \
    -e "s|on_bench: false|on_bench: true|" \
    -e '/^dds:/,/^$/ s/enabled: true/enabled: false/' \
    "$@" "$src/config/sim.yaml" > "$work/bench.yaml"
# start_driving [FAKE_DRIVES options...]: the fake drives ($fake), then a
# replay that drives them ($ramp, parked, a goal ahead); returns once they
# move, with fake_pid and ramp_pid set (fails the test if they never do).
start_driving() {
  "$fake" "$work/bench.yaml" --moving-file "$work/moving" "$@" > "$work/fake.txt" 2>&1 &
  fake_pid=$!
  pids+=("$fake_pid")
  "$ramp" replay --config "$work/bench.yaml" --pcap "$pcap" --sensor vlp16 --can --rate 0.2 \
    --static-pose 0,0,0 --goal 10,0 --status-period-s 0.5 > "$work/ramp.txt" 2>&1 &
  ramp_pid=$!
  pids+=("$ramp_pid")
  for _ in $(seq 600); do
    [ -f "$work/moving" ] && break
    kill -0 "$ramp_pid" 2>/dev/null || break
    sleep 0.05
  done
  [ -f "$work/moving" ] || { cat "$work/ramp.txt" "$work/fake.txt"; echo "FAIL: the drives never moved"; exit 1; }
}
