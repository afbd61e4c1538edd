#!/usr/bin/env bash
# The flight recorder survives SIGKILL: a driving ramp (a real capture
# replayed, a goal ahead) is killed with `kill -9`, and `ramp recorder` of its
# ring file must hold the cycles of its last second before the kill, decoded
# by the schema the file carries; CSV and plot export work on it. A recorder
# path that cannot be written is reported, and ramp runs on without it.
#   cli_kill_recorder.sh RAMP SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 src=$2 shared=$3
pcap=$shared/data/lidar/nebula_vlp16_from_db3.pcap
[ -f "$pcap" ] || { echo "SKIP: $pcap absent (../shared/data)"; exit 77; }
work=$(mktemp -d)
ramp_pid=
cleanup() { [ -n "$ramp_pid" ] && kill -9 "$ramp_pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
config() {  # config PATH: sim.yaml without DDS, recording to PATH
  sed -e '/^dds:/,/^$/ s/enabled: true/enabled: false/' \
      -e "/^flight_recorder:/,/^\$/ s|^  path: .*|  path: $1|" \
      -e '/^flight_recorder:/,/^$/ s|^  duration_s: .*|  duration_s: 30|' "$src/config/sim.yaml"
}
config "$work/flight.ring" > "$work/run.yaml"
"$ramp" replay --config "$work/run.yaml" --pcap "$pcap" --sensor vlp16 --rate 1 --loop \
  --static-pose 0,0,0 --goal 10,0 --status-period-s 0 > "$work/ramp.txt" 2>&1 &
ramp_pid=$!
# Three seconds of cycles (20 Hz), then the kill.
for _ in $(seq 200); do
  n=$("$ramp" recorder "$work/flight.ring" 2>/dev/null | sed -n 's/.*: \([0-9]*\) cycles kept.*/\1/p' || true)
  [ "${n:-0}" -ge 60 ] && break
  sleep 0.05
done
kill_t=$(date +%s.%N)
kill -9 "$ramp_pid"
wait "$ramp_pid" 2>/dev/null || true
ramp_pid=
"$ramp" recorder "$work/flight.ring" | tee "$work/summary.txt"
"$ramp" recorder "$work/flight.ring" --csv "$work/all.csv" > /dev/null
rows=$(($(wc -l < "$work/all.csv") - 1))
[ "$rows" -ge 60 ] || { cat "$work/ramp.txt"; echo "FAIL: $rows cycles recorded before the kill"; exit 1; }
last_t=$(tail -1 "$work/all.csv" | cut -d, -f1)
awk -v l="$last_t" -v k="$kill_t" 'BEGIN { exit !(l <= k && l >= k - 1.0) }' ||
  { echo "FAIL: newest cycle at $last_t, the kill at $kill_t: not within its last second"; exit 1; }
# The cycles are consecutive and the robot was driving towards the goal.
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
         NR > 2 && $col["cycle"] != prev + 1 { bad = 1 }
         { prev = $col["cycle"]; if ($col["drive_state"] == "driving") driving++ }
         END { exit !(bad == 0 && driving > 0) }' "$work/all.csv" ||
  { echo "FAIL: cycles not consecutive, or none driving"; exit 1; }
"$ramp" recorder "$work/flight.ring" --last 1 --csv - > "$work/last.csv"
# The newest second: at most 20 Hz worth (fewer when planning overran on
# a loaded machine), spanning no more than a second.
last_rows=$(($(wc -l < "$work/last.csv") - 1))
span=$(awk -F, 'NR == 2 { a = $1 } END { printf "%.3f", $1 - a }' "$work/last.csv")
[ "$last_rows" -ge 2 ] && [ "$last_rows" -le 21 ] &&
  awk -v s="$span" 'BEGIN { exit !(s <= 1.0) }' ||
  { echo "FAIL: --last 1 gave $last_rows cycles over $span s"; exit 1; }
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  "$ramp" recorder "$work/flight.ring" --last 2 --plot "$work/last.png" > /dev/null
  [ -s "$work/last.png" ] || { echo "FAIL: no plot"; exit 1; }
fi
# Not a recorder file: exit 1 and the reason.
rc=0
"$ramp" recorder "$work/run.yaml" > /dev/null 2> "$work/err.txt" || rc=$?
[ "$rc" -eq 1 ] && grep -q "not a ramp recorder file" "$work/err.txt" ||
  { cat "$work/err.txt"; echo "FAIL: a YAML file read as a recorder file (rc $rc)"; exit 1; }
# An unwritable path: reported at start-up, counted, and the robot runs.
config /nonexistent-dir/flight.ring > "$work/bad.yaml"
"$ramp" replay --config "$work/bad.yaml" --pcap "$pcap" --sensor vlp16 --rate 0 \
  --static-pose 0,0,0 --duration-s 2 --status-period-s 0 > "$work/bad.txt" 2>&1 ||
  { cat "$work/bad.txt"; echo "FAIL: ramp did not run without its recorder"; exit 1; }
grep -q "flight recorder off: /nonexistent-dir/flight.ring: cannot open" "$work/bad.txt" ||
  { cat "$work/bad.txt"; echo "FAIL: the unwritable recorder path was not reported"; exit 1; }
grep -q "flight_recorder.open_failures *1\|flight_recorder.open_failures=1" "$work/bad.txt" ||
  { cat "$work/bad.txt"; echo "FAIL: the recorder's open failure not counted"; exit 1; }
echo "PASS: $rows cycles recorded, the newest $(awk -v l="$last_t" -v k="$kill_t" 'BEGIN { printf "%.3f", k - l }') s before the kill"
