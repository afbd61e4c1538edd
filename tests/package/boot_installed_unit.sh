#!/usr/bin/env bash
# Boots a Debian 12 root with the ramp package installed under a real
# systemd as PID 1 (systemd-nspawn, private network: nothing leaves the
# container) and checks the installed ramp.service as the robot runs it:
# started at boot with its shipped config and `--rt strict`, as user ramp
# with exactly CAP_SYS_NICE and CAP_IPC_LOCK, no new privileges, a seccomp
# filter, SCHED_FIFO threads, its memory locked, /dev/cpu_dma_latency held,
# the flight recorder in its StateDirectory; restarted after a SIGKILL; and
# `systemctl stop` ends it with exit 0 within TimeoutStopSec. The limits
# that need cgroup controllers (MemoryMax, DevicePolicy, IPAddressDeny) are
# probed and reported, not required: a host with cgroup v1 (this CI machine)
# does not hand them to a container.
# Usage: boot_installed_unit.sh ROOT   (exit 77: cannot boot a container here)
set -euo pipefail
root=${1:?usage: boot_installed_unit.sh ROOT}
log() { echo "boot test: $*"; }
skip() {
  echo "SKIP: $*"
  exit 77
}
command -v systemd-nspawn > /dev/null || skip "systemd-nspawn not installed (Debian package systemd-container)"
[ -c /dev/cpu_dma_latency ] || skip "no /dev/cpu_dma_latency on this host"

work=$(mktemp -d)
nspawn_pid=
cleanup() {
  [ -z "$nspawn_pid" ] || kill "$nspawn_pid" 2> /dev/null || true
  [ -z "$nspawn_pid" ] || wait "$nspawn_pid" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# No udev runs in a container: make the device node as the package's udev
# rule says (its GROUP and MODE), a node of its own so the host's stays as it is.
rule=$root/lib/udev/rules.d/60-ramp.rules
group=$(sed -n 's/.*GROUP="\([^"]*\)".*/\1/p' "$rule")
mode=$(sed -n 's/.*MODE="\([^"]*\)".*/\1/p' "$rule")
gid=$(awk -F: -v g="$group" '$1 == g {print $3}' "$root/etc/group")
[ -n "$gid" ] || { log "FAIL: the rule's group '$group' is not in the installed root"; exit 1; }
read -r major minor < <(stat -c '%t %T' /dev/cpu_dma_latency)
mknod -m "$mode" "$work/cpu_dma_latency" c $((16#$major)) $((16#$minor))
chown "0:$gid" "$work/cpu_dma_latency"

chroot "$root" systemctl enable ramp.service > /dev/null 2>&1
# The container gets the two capabilities the unit grants (nspawn's default
# set lacks them); --keep-unit/--register=no: the host needs no systemd.
systemd-nspawn -D "$root" --boot --register=no --keep-unit --private-network \
  --bind="$work/cpu_dma_latency:/dev/cpu_dma_latency" \
  --capability=CAP_SYS_NICE,CAP_IPC_LOCK > "$work/console.log" 2>&1 &
nspawn_pid=$!

# The container's PID 1, seen from the host.
init=
for _ in $(seq 100); do
  init=$(pgrep -P "$nspawn_pid" 2> /dev/null | head -1 || true)
  [ -n "$init" ] && [ -S "/proc/$init/root/run/systemd/private" ] && break
  sleep 0.2
done
[ -n "$init" ] && [ -S "/proc/$init/root/run/systemd/private" ] || {
  tail -5 "$work/console.log"
  skip "the container's systemd did not come up (no container support here?)"
}
in_box() { nsenter -t "$init" -a env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin LC_ALL=C "$@"; }
prop() { in_box systemctl show -p "$1" --value ramp.service; }

# shellcheck source=tests/package/checks.sh
. "$(dirname "$0")/checks.sh"
wait_for() {  # seconds, command...: true once the command succeeds
  local n=$(($1 * 5))
  shift
  for _ in $(seq "$n"); do
    "$@" && return 0
    sleep 0.2
  done
  return 1
}
running_for() { [ "$(prop ActiveState)" = active ] && [ "$(prop SubState)" = running ]; }
# ramp's own "running" lines this boot, at least $1 (one per start).
ramp_says_running() { [ "$(in_box journalctl -b -u ramp.service -o cat --no-pager | grep -c '^ramp: running')" -ge "$1" ]; }

check "ramp.service active at boot" wait_for 30 running_for
check "ramp started its threads" wait_for 20 ramp_says_running 1
pid=$(prop MainPID)
status=$(in_box cat "/proc/$pid/status" 2> /dev/null || true)
field() { awk -v k="$1:" '$1 == k {print $2}' <<< "$status"; }
uid=$(awk -F: '$1 == "ramp" {print $3}' "$root/etc/passwd")
check "runs as user ramp (uid $uid)" test "$(field Uid)" = "$uid"
# CAP_IPC_LOCK (14) and CAP_SYS_NICE (23): 0x804000, effective and ambient.
check "capabilities exactly CAP_SYS_NICE CAP_IPC_LOCK (CapEff $(field CapEff))" \
  test "$(field CapEff)" = 0000000000804000
check "no new privileges" test "$(field NoNewPrivs)" = 1
check "a seccomp filter ($(field Seccomp_filters) filters)" test "$(field Seccomp)" = 2
check "memory locked (VmLck $(field VmLck) kB)" test "$(field VmLck)" -gt 0
# Thread policy is field 41 of /proc/PID/task/TID/stat (1: SCHED_FIFO).
fifo=$(in_box sh -c "for t in /proc/$pid/task/*; do
  [ \"\$(awk '{print \$41}' \$t/stat)\" = 1 ] && cat \$t/comm; done" | sort | tr '\n' ' ')
check "SCHED_FIFO threads: $fifo" test -n "$fifo"
holds_device() { in_box ls -l "/proc/$pid/fd" 2> /dev/null | grep -q cpu_dma_latency; }
check "/dev/cpu_dma_latency held" holds_device
check "flight recorder in the StateDirectory, owned by ramp" \
  test "$(stat -c %u "$root/var/lib/ramp/flight-recorder.ring" 2> /dev/null)" = "$uid"

# A crash: systemd restarts it (Restart=on-failure).
in_box sh -c "kill -KILL $pid"
restarted() { [ "$(prop NRestarts)" -ge 1 ] && [ "$(prop MainPID)" != "$pid" ] && running_for; }
check "restarted after SIGKILL" wait_for 15 restarted
check "the restarted ramp running" wait_for 20 ramp_says_running 2

# systemctl stop: SIGTERM, ramp's controlled stop and report, exit 0.
start=$(date +%s%N)
in_box systemctl stop ramp.service
stop_ms=$((($(date +%s%N) - start) / 1000000))
check "systemctl stop: exit $(prop ExecMainStatus), result $(prop Result), in $stop_ms ms" \
  test "$(prop ExecMainStatus)" = 0 -a "$(prop Result)" = success -a "$stop_ms" -lt 5000
printed_report() { in_box journalctl -b -u ramp.service -o cat --no-pager | grep -qE '^ +flight_recorder.records +[0-9]+ cycles'; }
check "the stop printed ramp's report" wait_for 5 printed_report

# The cgroup-backed limits: reported, not required (see the header). Each
# probe is a script run by a oneshot unit with one limit set.
probe() {  # name, unit line, script body: prints the verdict the script printed
  printf '%s\n' "$3" > "$root/usr/local/bin/probe-$1"
  printf '[Service]\nType=oneshot\n%s\nExecStart=/bin/bash /usr/local/bin/probe-%s\n' "$2" "$1" \
    > "$root/etc/systemd/system/probe-$1.service"
  in_box systemctl daemon-reload
  in_box systemctl start "probe-$1.service" > /dev/null 2>&1 || true
  in_box journalctl -b -u "probe-$1.service" -o cat --no-pager | grep -E '^(enforced|not enforced)' | tail -1
  rm -f "$root/usr/local/bin/probe-$1" "$root/etc/systemd/system/probe-$1.service"
}
log "MemoryMax: $(probe mem MemoryMax=8M 'x=$(head -c 50000000 /dev/zero | tr "\0" a) &&
  echo "not enforced (50 MB held under MemoryMax=8M)" || echo enforced')"
log "IPAddressDeny: $(probe ip IPAddressDeny=any 'if echo x > /dev/udp/127.0.0.1/9; then
  echo "not enforced (a datagram sent under IPAddressDeny=any)"; else echo enforced; fi')"
log "DevicePolicy: $(probe dev DevicePolicy=closed 'if : < /dev/cpu_dma_latency; then
  echo "not enforced (the device opened under DevicePolicy=closed)"; else echo enforced; fi')"

in_box systemctl poweroff > /dev/null 2>&1 || true
wait_for 20 sh -c "! kill -0 $nspawn_pid 2> /dev/null" || true
exit $fail
