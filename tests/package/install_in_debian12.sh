#!/usr/bin/env bash
# Installs the amd64 ramp package into a clean Debian 12 root and checks it
# there: apt resolves its computed dependencies from Debian's archive,
# `ramp --version`, `ramp check-config /etc/ramp/warthog.yaml` and
# `systemd-analyze verify` of the installed unit pass, the unit's
# Documentation= files, the ramp user and the conffiles exist; lintian
# reports no error on the packages (its warnings are printed); the ramp-sim
# package, unpacked on the host, runs a trial from its installed files; the
# installed root then boots under systemd (boot_installed_unit.sh).
# Usage: install_in_debian12.sh BUILD_DIR
# The root is a debootstrap minbase bookworm (with systemd) from the mirror
# the host's apt uses, cached in $RAMP_CACHE_DIR (default /var/cache/ramp) as
# debian12-root-<digest> (of the debootstrap command) and made again when
# missing or older than 7 days; each run installs into a copy of it.
# Skips (exit 77) where it cannot run: not root, no debootstrap or lintian,
# no chroot or mount, or the archive out of reach.
set -euo pipefail
build=${1:?usage: install_in_debian12.sh BUILD_DIR}
skip() {
  echo "SKIP: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root (debootstrap, chroot, mount)"
command -v debootstrap > /dev/null || skip "debootstrap not installed (Debian package debootstrap)"
command -v lintian > /dev/null || skip "lintian not installed (Debian package lintian)"

# The mirror the host's apt uses for bookworm (deb822 or one-line sources).
mirror=${RAMP_DEBIAN_MIRROR:-$({ cat /etc/apt/sources.list.d/*.sources /etc/apt/sources.list 2> /dev/null || true; } |
  awk '/^URIs:/ {u = $2} /^Suites:.*bookworm( |$)/ && u {print u; exit}
       /^deb .* bookworm( |$)/ {for (i = 2; i <= NF; i++) if ($i ~ /^https?:/) {print $i; exit}}')}
mirror=${mirror:-http://deb.debian.org/debian}
cache=${RAMP_CACHE_DIR:-/var/cache/ramp}
bootstrap=(debootstrap --variant=minbase --include=systemd bookworm)
digest=$(echo "${bootstrap[*]} $mirror" | sha256sum | cut -c1-16)
root=$cache/debian12-root-$digest
work=$build/package-test
log() { echo "package test: $*"; }

# The cached root: debootstrap, then apt's indexes, so a run only updates them.
make_root() {
  local tmp=$root.tmp start=$SECONDS
  rm -rf "$tmp"
  log "debootstrap bookworm from $mirror into $root (not cached yet)"
  if ! "${bootstrap[@]}" "$tmp" "$mirror" > "$cache/debootstrap.log" 2>&1; then
    tail -5 "$cache/debootstrap.log"
    rm -rf "$tmp"
    skip "debootstrap failed (archive $mirror out of reach?); log in $cache/debootstrap.log"
  fi
  touch "$tmp/.ramp-root-made"
  mv "$tmp" "$root"
  log "made the root in $((SECONDS - start)) s ($(du -sh "$root" | cut -f1))"
}
mkdir -p "$cache"
exec 9> "$cache/debian12-root.lock"
flock 9
for old in "$cache"/debian12-root-*; do
  [ -d "$old" ] && [ "$old" != "$root" ] && rm -rf "$old"
done
if [ ! -f "$root/.ramp-root-made" ] || [ -n "$(find "$root/.ramp-root-made" -mtime +7)" ]; then
  rm -rf "$root"
  make_root
fi

# The packages of this build, made afresh (cmake/packaging.cmake).
start=$SECONDS
rm -rf "$work"
mkdir -p "$work"
cpack --config "$build/CPackConfig.cmake" -B "$work/debs" > "$work/cpack.log" 2>&1 || {
  cat "$work/cpack.log"
  exit 1
}
debs=("$work"/debs/*.deb)
deb=$(ls "$work"/debs/ramp_*_amd64.deb)
log "packages: ${debs[*]##*/} ($((SECONDS - start)) s)"

# shellcheck source=tests/package/checks.sh
. "$(dirname "$0")/checks.sh"

# lintian: no error; the warnings and the rest are printed.
lint=$(lintian --no-cfg --fail-on none "${debs[@]}" 2>&1 | { grep -v '^running with root privileges' || true; })
[ -z "$lint" ] || echo "$lint"
check "lintian reports no error" sh -c "! echo \"\$1\" | grep -q '^E: '" sh "$lint"

# The bench's package, unpacked beside ramp's (the host has MuJoCo): its
# ramp-sim runs a trial outside any source tree, on the scenario and robot
# config it installs.
sim_deb=$(ls "$work"/debs/ramp-sim_*_amd64.deb 2> /dev/null || true)
if [ -n "$sim_deb" ]; then
  stage=$work/stage
  dpkg-deb -x "$deb" "$stage"
  dpkg-deb -x "$sim_deb" "$stage"
  # From a folder outside the source tree, which ramp-sim would otherwise find above it.
  outside=$(mktemp -d)
  check "the unpacked ramp-sim runs a trial of its installed gentle10 scenario" sh -c "cd '$outside' &&
    CYCLONEDDS_URI=file://$stage/usr/share/ramp-sim/config/cyclonedds-loopback.xml \
    '$stage/usr/bin/ramp-sim' run --scenario '$stage/usr/share/ramp-sim/config/scenarios/gentle10.yaml' \
      --seed 1 > '$work/ramp-sim.log' 2>&1 && grep -q 'gentle10 ramp seed 1: goal at' '$work/ramp-sim.log'"
  rm -rf "$outside"
else
  log "no ramp-sim package (built without MuJoCo): its check skipped"
fi

# A copy of the clean root, with /proc and the host's resolver, removed at exit.
chroot_dir=$work/root
start=$SECONDS
cp -a "$root" "$chroot_dir"
cleanup() {
  umount "$chroot_dir/proc" 2> /dev/null || true
  rm -rf "$chroot_dir"
}
trap cleanup EXIT
mount -t proc proc "$chroot_dir/proc" || skip "cannot mount /proc in the root"
cp /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
in_root() { chroot "$chroot_dir" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin LC_ALL=C "$@"; }
in_root true || skip "chroot does not run here"
cp "$deb" "$chroot_dir/tmp/"
in_root apt-get update -qq || skip "apt-get update in the root failed (archive out of reach?)"
if ! in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  "/tmp/${deb##*/}" > "$work/apt.log" 2>&1; then
  cat "$work/apt.log"
  log "FAIL: apt-get install of ${deb##*/} in the clean root"
  exit 1
fi
log "installed ${deb##*/} and its dependencies in $((SECONDS - start)) s"

check "ramp --version" in_root ramp --version
check "ramp check-config /etc/ramp/warthog.yaml" sh -c "chroot '$chroot_dir' ramp check-config /etc/ramp/warthog.yaml > '$work/check-config.log'"
unit=/lib/systemd/system/ramp.service
verify=$(in_root systemd-analyze verify "$unit" 2>&1) && [ -z "$verify" ] ||
  { echo "$verify"; fail=1; log "FAIL: systemd-analyze verify $unit"; }
[ -n "$verify" ] || log "ok: systemd-analyze verify $unit"
for doc in $(sed -n 's/^Documentation=//p' "$chroot_dir$unit"); do
  check "Documentation= $doc is installed" test -f "$chroot_dir${doc#file://}"
done
check "the ramp user (sysusers.d)" in_root getent passwd ramp
check "the udev rule" test -f "$chroot_dir/lib/udev/rules.d/60-ramp.rules"
# Every file the package puts in /etc is a conffile (an upgrade keeps local edits).
conffiles=$(in_root dpkg-query -W -f='${Conffiles}\n' ramp | awk '{print $1}')
etc_files=$(in_root dpkg-query -L ramp | grep '^/etc/' | while read -r f; do
  [ -d "$chroot_dir$f" ] || echo "$f"
done)
check "/etc files: $(echo $etc_files)" test -n "$etc_files"
for f in $etc_files; do
  check "$f is a conffile" grep -qx "$f" <<< "$conffiles"
done

# The installed unit under a real systemd as PID 1 (its own /proc).
umount "$chroot_dir/proc"
boot=0
"$(dirname "$0")/boot_installed_unit.sh" "$chroot_dir" || boot=$?
case $boot in
  0) log "ok: the installed unit under systemd as PID 1" ;;
  77) log "the boot check skipped (see above)" ;;
  *)
    log "FAIL: the installed unit under systemd as PID 1"
    fail=1
    ;;
esac
exit $fail
