#!/usr/bin/env bash
# run_socketcan_qemu.sh CHECK_BINARY [WORKDIR]
# Boots Debian's full amd64 kernel under qemu-system-x86_64 (TCG) with a
# busybox initramfs, loads can, can-raw, can-dev and vcan, creates vcan0 and
# runs the static SocketCAN check binary there (this host kernel has no
# AF_CAN). Exit 77 (ctest SKIP) when the kernel, its CAN modules, qemu,
# busybox or cpio are missing.
set -euo pipefail
check=$1
work=${2:-$(mktemp -d)}
skip() { echo "SKIP: $*"; exit 77; }

kernel=$(ls /boot/vmlinuz-* 2>/dev/null | sort -V | tail -1 || true)
[ -n "$kernel" ] && [ -r "$kernel" ] || skip "no readable /boot/vmlinuz-*"
kver=${kernel#/boot/vmlinuz-}
mods=/usr/lib/modules/$kver
[ -d "$mods" ] || mods=/lib/modules/$kver
[ -d "$mods" ] || skip "no modules for $kver"
command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 not installed"
command -v cpio >/dev/null || skip "cpio not installed"
busybox=$(command -v busybox || true)
[ -n "$busybox" ] || skip "busybox not installed"

root=$work/initramfs
rm -rf "$root"
mkdir -p "$root"/{bin,proc,sys,dev,tmp,mods}
cp "$busybox" "$root/bin/busybox"
for t in sh mount insmod ip poweroff echo cat sleep; do ln -sf busybox "$root/bin/$t"; done
for m in kernel/net/can/can.ko kernel/net/can/can-raw.ko kernel/drivers/net/can/dev/can-dev.ko \
         kernel/drivers/net/can/vcan.ko; do
  src=$(ls "$mods/$m"* 2>/dev/null | head -1 || true)
  [ -n "$src" ] || skip "module $m missing for $kver"
  case "$src" in
    *.xz) xz -dc "$src" > "$root/mods/$(basename "${src%.xz}")" ;;
    *.zst) zstd -dqc "$src" > "$root/mods/$(basename "${src%.zst}")" ;;
    *) cp "$src" "$root/mods/" ;;
  esac
done
cp "$check" "$root/socketcan_check"
cat > "$root/init" <<'INIT'
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev 2>/dev/null
for m in can can-raw can-dev vcan; do insmod /mods/$m.ko || echo "insmod $m failed"; done
ip link add dev vcan0 type vcan && ip link set up vcan0
/socketcan_check vcan0
echo "RAMP-RESULT rc=$?"
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initramfs.cpio.gz"

log=$work/qemu.log
timeout 240 qemu-system-x86_64 -accel tcg -m 512 -nographic -no-reboot -nic none \
  -kernel "$kernel" -initrd "$work/initramfs.cpio.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init" </dev/null >"$log" 2>&1 || true
grep -E "^(PASS|FAIL|     |socketcan_check|insmod|RAMP-RESULT)" "$log" || true
if grep -q "RAMP-RESULT rc=0" "$log"; then
  echo "socketcan kernel test: passed on $kver"
  exit 0
fi
echo "socketcan kernel test: FAILED (log: $log)"
tail -30 "$log"
exit 1
