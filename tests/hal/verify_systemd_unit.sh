#!/bin/sh
# config/ramp.service passes `systemd-analyze verify` with no warning at all
# (verify exits 0 on unknown keys and bad values: its output is the verdict),
# keeps the real-time promises (only CAP_SYS_NICE and CAP_IPC_LOCK, real-time
# limits set, nothing that forbids SCHED_FIFO or hides /dev/cpu_dma_latency)
# and its hardening: devices, address families, IP peers and bound ports as
# the shipped config uses them, a memory ceiling, no restart after the
# CAN-fault exit, and an exposure of `systemd-analyze security` no worse than
# RAMP_UNIT_MAX_EXPOSURE.
# Skips (exit 77) where systemd-analyze is not installed (Debian: systemd).
unit=${1:?usage: verify_systemd_unit.sh UNIT SOURCE_DIR}
src=${2:?usage: verify_systemd_unit.sh UNIT SOURCE_DIR}
max_exposure=2.0
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "SKIP: systemd-analyze not installed (Debian package systemd)"
  exit 77
fi
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
# verify also checks that ExecStart's binary exists: stand in /bin/true for
# the packaged /usr/bin/ramp (the unit is under test, not the binary; the
# package test verifies the installed unit with the installed binary).
sed 's#^ExecStart=/usr/bin/ramp #ExecStart=/bin/true #' "$unit" >"$tmp/ramp.service"
fail=0
grep -q '^ExecStart=/bin/true run ' "$tmp/ramp.service" || {
  echo "FAIL: ExecStart does not run /usr/bin/ramp run ..."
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
for key in RestrictRealtime PrivateDevices; do
  if grep -q "^$key=" "$unit"; then
    echo "FAIL: $key= breaks real time (SCHED_FIFO or /dev/cpu_dma_latency)"
    fail=1
  fi
done

# Devices and sockets: only what ramp opens.
expect 'DevicePolicy=closed'
expect 'DeviceAllow=/dev/cpu_dma_latency rw'
expect 'RestrictAddressFamilies=AF_UNIX AF_INET AF_INET6 AF_CAN AF_NETLINK'
expect 'IPAddressDeny=any'
# Every port but 0 (Cyclone's transmit socket binds port 0; `any` would refuse it).
expect 'SocketBindDeny=1-65535'
expect 'SocketBindDeny=tcp'
grep -q '^SocketBindDeny=any' "$unit" && {
  echo "FAIL: SocketBindDeny=any refuses Cyclone's bind to port 0"
  fail=1
}
grep -q '^MemoryMax=[0-9]' "$unit" || {
  echo "FAIL: no MemoryMax="
  fail=1
}
# The LiDAR ports of the config the unit runs are bindable, and its source
# is an allowed peer.
config=$src/config/$(sed -n 's#^ExecStart=.* --config /etc/ramp/\([^ ]*\).*#\1#p' "$unit")
for key in data_port position_port; do
  port=$(sed -n "s/^  $key: *\([0-9]*\).*/\1/p" "$config")
  expect "SocketBindAllow=udp:${port:-?}"
done
lidar_ip=$(sed -n 's/^  allowed_sources: *\[\([0-9.]*\).*/\1/p' "$config")
grep -q "^IPAddressAllow=.* ${lidar_ip:-?}\( \|\$\)" "$unit" || {
  echo "FAIL: the LiDAR source $lidar_ip of $config is not in IPAddressAllow="
  fail=1
}
# No restart after a drive fault the reset policy leaves standing.
can_exit=$(sed -n 's/^ *kExitCanFailure = \([0-9]*\),.*/\1/p' "$src/app/runtime/exit_code.hpp")
grep -q "^RestartPreventExitStatus=.*\<${can_exit:-?}\>" "$unit" || {
  echo "FAIL: RestartPreventExitStatus= lacks the CAN-fault exit ${can_exit:-?}"
  fail=1
}

# The exposure score, offline (systemd need not be PID 1).
exposure=$(systemd-analyze security --offline=true "$tmp/ramp.service" 2>&1 |
  sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
if [ -z "$exposure" ] || ! awk -v e="$exposure" -v m="$max_exposure" 'BEGIN {exit !(e <= m)}'; then
  echo "FAIL: systemd-analyze security exposure '${exposure}' above $max_exposure"
  fail=1
else
  echo "systemd-analyze security exposure: $exposure (at most $max_exposure)"
fi
[ $fail -eq 0 ] && echo "ok: $unit"
exit $fail
