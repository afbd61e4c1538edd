#!/bin/sh
# config/ramp.service passes `systemd-analyze verify` with no warning at all
# (verify exits 0 on unknown keys and bad values: its output is the verdict),
# and keeps the real-time promises: only CAP_SYS_NICE and CAP_IPC_LOCK, real
# time limits set, nothing that forbids SCHED_FIFO or hides /dev/cpu_dma_latency.
# Skips (exit 77) where systemd-analyze is not installed (Debian: systemd).
unit=${1:?usage: verify_systemd_unit.sh UNIT}
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "SKIP: systemd-analyze not installed (Debian package systemd)"
  exit 77
fi
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
# verify also checks that ExecStart's binary exists: stand in /bin/true for
# the installed /usr/local/bin/ramp (the unit is under test, not the binary).
sed 's#^ExecStart=/usr/local/bin/ramp #ExecStart=/bin/true #' "$unit" >"$tmp/ramp.service"
fail=0
grep -q '^ExecStart=/bin/true run ' "$tmp/ramp.service" || {
  echo "FAIL: ExecStart does not run /usr/local/bin/ramp run ..."
  fail=1
}
out=$(systemd-analyze verify "$tmp/ramp.service" 2>&1)
rc=$?
if [ $rc -ne 0 ] || [ -n "$out" ]; then
  echo "FAIL: systemd-analyze verify (exit $rc):"
  echo "$out"
  fail=1
fi
expect() {
  grep -qx "$1" "$unit" || {
    echo "FAIL: missing line: $1"
    fail=1
  }
}
expect 'AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK'
expect 'CapabilityBoundingSet=CAP_SYS_NICE CAP_IPC_LOCK'
expect 'LimitRTPRIO=90'
expect 'LimitMEMLOCK=infinity'
expect 'NoNewPrivileges=yes'
expect 'User=ramp'
for key in RestrictRealtime PrivateDevices DeviceAllow ProtectClock; do
  if grep -q "^$key=" "$unit"; then
    echo "FAIL: $key= breaks real time (SCHED_FIFO or /dev/cpu_dma_latency)"
    fail=1
  fi
done
[ $fail -eq 0 ] && echo "ok: $unit"
exit $fail
