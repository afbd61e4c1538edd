#!/usr/bin/env bash
# The exit status of `ramp replay` / `ramp run` says what happened (README
# "Exit status"): 0 end of replay, 1 start-up failure (and --rt strict says
# nothing about continuing), 3 LiDAR read error, 4 a drive fault the reset
# policy leaves standing (the status names the drive and the fault). And a
# missing CAN peer at start-up is waited for, not a failure.
#   cli_exit_codes.sh RAMP FAKE_DRIVES SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 fake=$2
# shellcheck source=can_bench_env.sh
source "$(dirname "$0")/can_bench_env.sh" "$3" "$4" \
  -e "s|fault_reset: automatic|fault_reset: never|" \
  -e "s|recovery_backoff_max_s: 5.0|recovery_backoff_max_s: 0.4|"
expect() {  # expect CODE TEXT: the last run's status and a line of its output
  [ "$rc" -eq "$1" ] || { cat "$work/out.txt"; echo "FAIL: exit status $rc, expected $1"; exit 1; }
  grep -q -- "$2" "$work/out.txt" || { cat "$work/out.txt"; echo "FAIL: no '$2'"; exit 1; }
}

# 0: the end of a replay.
rc=0
"$ramp" replay --config "$work/bench.yaml" --pcap "$pcap" --sensor vlp16 --status-period-s 0 \
  > "$work/out.txt" 2>&1 || rc=$?
expect 0 "stopped cleanly"

# 3: a capture cut in the middle of a record is a read error, not an end of file.
head -c 200000 "$pcap" > "$work/cut.pcap"
rc=0
"$ramp" replay --config "$work/bench.yaml" --pcap "$work/cut.pcap" --sensor vlp16 \
  --status-period-s 0 > "$work/out.txt" 2>&1 || rc=$?
expect 3 "LiDAR read error: truncated dump file"

# 1: --rt strict and a CPU that does not exist: fails, without "continuing".
sed -e "s|rt_mode: off |rt_mode: strict |" -e "s|planner_cpu: -1|planner_cpu: 1023|" \
  "$work/bench.yaml" > "$work/strict.yaml"
rc=0
"$ramp" replay --config "$work/strict.yaml" --pcap "$pcap" --sensor vlp16 --status-period-s 0 \
  > "$work/out.txt" 2>&1 || rc=$?
expect 1 "start-up failed: real-time set-up (strict)"
! grep -q "continuing" "$work/out.txt" || { cat "$work/out.txt"; echo "FAIL: strict said 'continuing'"; exit 1; }

# No CAN peer at start-up: ramp waits and says so; the drives come later and
# drive; then the left drive faults with can.fault_reset: never -> 4.
"$ramp" replay --config "$work/bench.yaml" --pcap "$pcap" --sensor vlp16 --can --rate 0.1 \
  --static-pose 0,0,0 --goal 10,0 --status-period-s 0.1 > "$work/out.txt" 2>&1 &
ramp_pid=$!
pids+=("$ramp_pid")
for _ in $(seq 300); do
  grep -q "stopped: waiting for the drives" "$work/out.txt" && break
  kill -0 "$ramp_pid" 2>/dev/null || break
  sleep 0.05
done
grep -q "stopped: waiting for the drives" "$work/out.txt" ||
  { cat "$work/out.txt"; echo "FAIL: no 'waiting for the drives' without a peer"; exit 1; }
"$fake" "$work/bench.yaml" --moving-file "$work/moving" --fault-after-s 0.3 --run-s 30 \
  > "$work/fake.txt" 2>&1 &
pids+=("$!")
rc=0
wait "$ramp_pid" || rc=$?
[ -f "$work/moving" ] || { cat "$work/out.txt"; echo "FAIL: the drives never moved"; exit 1; }
expect 4 "CAN failure: left drive (node 1): fault, error 0x2310 (current)"
grep -q "^state: stopping: drive fault" "$work/out.txt" &&
  grep -q "^wheels: left drive (node 1): fault, error 0x2310" "$work/out.txt" ||
  { cat "$work/out.txt"; echo "FAIL: the report must name the state and the faulted drive"; exit 1; }
echo "PASS: exit status 0, 1, 3, 4; waits for a missing CAN peer"
