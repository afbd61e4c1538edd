#!/usr/bin/env bash
# SIGTERM is a stop category 1: a driving ramp against fake CiA 402 drives
# (own process, seqpacket CAN transport) ramps the wheels down at
# watchdog.stop_decel_mps2 (reason "shutdown") and only then sends Shutdown,
# exiting 0. The fake drives trace the left drive's target velocity and state.
#   cli_sigterm_ramp_down.sh RAMP FAKE_DRIVES SOURCE_DIR SHARED_DIR
set -euo pipefail
ramp=$1 fake=$2
# shellcheck source=can_bench_env.sh
source "$(dirname "$0")/can_bench_env.sh" "$3" "$4"
start_driving --run-s 60 --trace-file "$work/trace.txt"
# The replay at 0.2x drives in bursts: signal while the wheels turn.
for _ in $(seq 1000); do
  awk 'END { exit !($2 == "velocity" && ($3 >= 150 || $3 <= -150)) }' "$work/trace.txt" && break
  sleep 0.01
done
echo "$(awk '{ t = $1 } END { print t }' "$work/trace.txt") sigterm" >> "$work/trace.txt"
kill -TERM "$ramp_pid"
rc=0
wait "$ramp_pid" || rc=$?
sleep 0.2
cat "$work/ramp.txt"
[ "$rc" -eq 0 ] || { echo "FAIL: SIGTERM gave exit status $rc"; exit 1; }
grep -q "stopped cleanly" "$work/ramp.txt" || { echo "FAIL: no clean stop"; exit 1; }
decel=$(sed -n 's/^  stop_decel_mps2: \([0-9.]*\).*/\1/p' "$work/bench.yaml")
counts=$(sed -n 's/^  counts_per_mps: \([0-9.]*\).*/\1/p' "$work/bench.yaml")
rate=$(sed -n 's/^  rate_hz: \([0-9.]*\).*/\1/p' "$work/bench.yaml" | head -1)
# After the SIGTERM mark: velocities falling by at most decel / rate a cycle
# (plus a count of rounding), reaching 0, then the state leaving Operation
# Enabled (Shutdown), never before zero.
awk -v decel="$decel" -v counts="$counts" -v rate="$rate" '
  $2 == "sigterm" { after = 1; next }
  !after { if ($2 == "velocity") v = $3; next }
  $2 == "velocity" {
    # The first change may still be the cycle before the signal took effect.
    if (seen++ > 0) {
      step = (v < 0 ? -v : v) - ($3 < 0 ? -$3 : $3)
      if (step < -1) { print "FAIL: speed rose during the ramp-down"; bad = 1 }
      if (step > decel / rate * counts * 1.05 + 1) { printf "FAIL: fell %d counts in one step (allowed %.0f)\n", step, decel / rate * counts; bad = 1 }
      if (first == "") { first = prev_t; v0 = v }
      steps++
    }
    v = $3; prev_t = $1
    if (v == 0 && zero == "") zero = $1
    next
  }
  $2 == "state" && $3 != "operation" {
    if (zero == "") { print "FAIL: Shutdown before the wheels reached zero"; bad = 1 }
    shut = $1
  }
  END {
    if (bad) exit 1
    if (zero == "" || shut == "") { print "FAIL: no ramp to zero followed by Shutdown"; exit 1 }
    if (steps < 1) { print "FAIL: stopped at once, no ramp"; exit 1 }
    printf "PASS: %d counts ramped to 0 in %d steps over %.3f s (decel %s m/s^2), Shutdown %.3f s later\n", v0, steps, zero - first, decel, shut - zero
  }' "$work/trace.txt" || { cat "$work/trace.txt"; exit 1; }
