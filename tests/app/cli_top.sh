#!/usr/bin/env bash
# `ramp top` against a running replay, in a real terminal (tmux): it shows the
# live status and the map, and exits cleanly on q.
#   cli_top.sh RAMP_BINARY SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 src=$2 shared=$3
pcap=$shared/data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap
command -v tmux > /dev/null || { echo "SKIP: no tmux"; exit 77; }
[ -f "$pcap" ] || { echo "SKIP: $pcap absent"; exit 77; }
: "${CYCLONEDDS_URI:?DDS must stay on loopback: set CYCLONEDDS_URI}"
work=$(mktemp -d)
sock=ramp-top-$$
cleanup() {
  tmux -L "$sock" kill-server 2> /dev/null || true
  [ -n "${replay:-}" ] && kill "$replay" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
# A domain of its own (from the pid, not random) and a slow replay (~8 s).
domain=$((100 + $$ % 100))
sed -e "s/  domain_id: 0/  domain_id: $domain/" -e "s/  samples: 8192/  samples: 1024/" \
  -e "s/  slice_deg: 90.0/  slice_deg: 30.0/" "$src/config/sim.yaml" > "$work/sim.yaml"
"$ramp" replay --config "$work/sim.yaml" --pcap "$pcap" --sensor vlp16 --rate 0.05 \
  --goal 8,0 --status-period-s 0 > "$work/replay.txt" 2>&1 &
replay=$!
tmux -L "$sock" new-session -d -x 110 -y 60 \
  "env CYCLONEDDS_URI='$CYCLONEDDS_URI' '$ramp' top --config '$work/sim.yaml'; echo TOP-EXIT=\$?; sleep 30"
seen=0
for _ in $(seq 1 100); do
  tmux -L "$sock" capture-pane -p > "$work/pane.txt"
  if grep -q "ramp top  \[" "$work/pane.txt" && grep -q "^map " "$work/pane.txt"; then
    seen=1
    break
  fi
  sleep 0.1
done
cat "$work/pane.txt"
[ "$seen" = 1 ] || { echo "FAIL: no status and map on screen"; cat "$work/replay.txt"; exit 1; }
grep -q "goal (8.0, 0.0)" "$work/pane.txt" || { echo "FAIL: the goal is not shown"; exit 1; }
tmux -L "$sock" send-keys q
for _ in $(seq 1 50); do
  tmux -L "$sock" capture-pane -p > "$work/pane.txt"
  grep -q "TOP-EXIT=0" "$work/pane.txt" && { echo "PASS: ramp top showed the stack and quit on q"; exit 0; }
  sleep 0.1
done
echo "FAIL: ramp top did not exit 0 on q"
cat "$work/pane.txt"
exit 1
