#!/usr/bin/env bash
# Drives stop by themselves when ramp dies: `kill -9` of a driving ramp
# against fake CiA 402 drives (own process, seqpacket CAN transport) must
# leave them standing still within can.consumer_heartbeat_timeout_s (plus one
# step of the fake) after ramp's last NMT master heartbeat. The drives' own
# command watchdog is set to 10 s, so only the heartbeat can stop them in time.
#   cli_kill_standstill.sh RAMP FAKE_DRIVES SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 fake=$2
# shellcheck source=can_bench_env.sh
source "$(dirname "$0")/can_bench_env.sh" "$3" "$4"
start_driving --command-timeout-s 10
kill -9 "$ramp_pid"
rc=0
wait "$fake_pid" || rc=$?
cat "$work/fake.txt"
[ "$rc" -eq 0 ] || { tail -5 "$work/ramp.txt"; echo "FAIL: fake drives exit $rc"; exit 1; }
timeout=$(sed -n 's/^  consumer_heartbeat_timeout_s: \([0-9.]*\).*/\1/p' "$work/bench.yaml")
took=$(sed -n 's/^standstill: \([0-9.]*\) s after.*/\1/p' "$work/fake.txt")
# One fake step (2 ms) plus scheduling slack on a loaded 2-core box.
awk -v t="$took" -v lim="$timeout" 'BEGIN { exit !(t <= lim + 0.05) }' ||
  { echo "FAIL: standstill after $took s, allowed $timeout s + 0.05 s"; exit 1; }
echo "PASS: standstill $took s after ramp's last heartbeat (timeout $timeout s)"
