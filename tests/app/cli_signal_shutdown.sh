#!/usr/bin/env bash
# `ramp run` shuts down cleanly on SIGINT and on SIGTERM: exit status 0, the
# threads joined, the final report printed.
#   cli_signal_shutdown.sh RAMP_BINARY SOURCE_DIR
set -euo pipefail
ramp=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Own ports, so this can run beside the UDP tests.
port=$((30000 + $$ % 20000))
sed -e "s/data_port: 2368/data_port: $port/" -e "s/position_port: 8308/position_port: 0/" \
  "$src/config/sim.yaml" > "$work/sim.yaml"
# SIGINT without odometry, SIGTERM with a parked robot but no LiDAR packets:
# each run must say which input is missing.
for sig in INT TERM; do
  if [ "$sig" = INT ]; then
    extra=() why="stopping: odometry stale"
  else
    extra=(--static-pose 0,0,0) why="stopping: lidar stale"
  fi
  "$ramp" run --config "$work/sim.yaml" --no-can --goal 10,0 --status-period-s 0.2 "${extra[@]}" \
    > "$work/out.txt" 2>&1 &
  pid=$!
  # Signal once the status has said why it stops (start-up takes seconds on a
  # loaded machine: a fixed sleep made this test flaky).
  for _ in $(seq 300); do
    grep -q "$why" "$work/out.txt" 2>/dev/null && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -"$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  cat "$work/out.txt"
  [ "$rc" -eq 0 ] || { echo "FAIL: SIG$sig gave exit status $rc"; exit 1; }
  grep -q "stopped cleanly" "$work/out.txt" || { echo "FAIL: no clean stop on SIG$sig"; exit 1; }
  grep -q "$why" "$work/out.txt" || { echo "FAIL: the status must say '$why'"; exit 1; }
done
echo "PASS: clean shutdown on SIGINT and SIGTERM"
