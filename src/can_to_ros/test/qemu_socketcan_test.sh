#!/usr/bin/env bash
# qemu_socketcan_integration: the project's SocketCAN binaries on a real (virtual) CAN bus.
#
# This machine's kernel has no AF_CAN, so the test boots Debian's own kernel under qemu
# (software emulation, -accel tcg), mounts the host's root read-only over 9p, chroots into it,
# creates vcan0/vcan1 and runs test/qemu_socketcan_guest.sh there: the SocketCAN gtests,
# socketcan_bridge rx against cansend, socketcan_bridge tx against candump, interface down/up.
# The guest writes its logs to a writable 9p share; test/qemu_socketcan_check.py checks them
# here on the host (Python under TCG is too slow).
#
# usage: qemu_socketcan_test.sh <bin_dir> <work_dir> <cache_dir> [<guest script>]
#   bin_dir: devel/lib/can_to_ros (socketcan_bridge, socketcan_test)
#   cache_dir: where Debian's kernel and busybox-static .debs are fetched once (apt-get download)
# Exit 77 (CTest SKIP_RETURN_CODE) only when qemu cannot run at all.
set -euo pipefail
SKIP=77
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin_dir="$(cd "$1" && pwd)"
work="$2"
cache="$3"
guest_script="${4:-qemu_socketcan_guest.sh}"  # qemu_socketcan_bench.sh uses its own
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH

skip() { echo "SKIPPED: $*" >&2; exit "$SKIP"; }
fail() { echo "FAILED: $*" >&2; exit 1; }

command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 is not installed (apt package qemu-system-x86)"
for tool in cpio gzip dpkg-deb; do command -v "$tool" >/dev/null || skip "$tool is not installed"; done
for b in socketcan_bridge socketcan_test socketcan_bench; do
  [ -x "$bin_dir/$b" ] || fail "$bin_dir/$b not built"
done
for tool in cansend candump ip; do command -v "$tool" >/dev/null || fail "$tool missing (can-utils, iproute2)"; done

# 1. Debian's kernel and busybox-static, downloaded once (no install), unpacked into the cache.
mkdir -p "$cache"
if ! ls "$cache"/root/boot/vmlinuz-* >/dev/null 2>&1 || [ ! -x "$cache/root/bin/busybox" ]; then
  kpkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
  [ -n "$kpkg" ] || skip "no Debian kernel package known to apt (apt-cache depends linux-image-amd64)"
  echo "qemu test: fetching $kpkg and busybox-static into $cache" >&2
  (cd "$cache" && rm -f ./*.deb && apt-get download -q "$kpkg" busybox-static >/dev/null 2>&1) ||
    skip "cannot download $kpkg / busybox-static with apt-get download (no package registry?)"
  rm -rf "$cache/root" && mkdir -p "$cache/root"
  for d in "$cache"/*.deb; do dpkg-deb -x "$d" "$cache/root"; done
fi
vmlinuz=$(ls "$cache"/root/boot/vmlinuz-* | head -1)
kver=${vmlinuz##*/vmlinuz-}
moddir="$cache/root/lib/modules/$kver/kernel"

# 2. initramfs: busybox, the modules for CAN and for 9p over virtio, and /init.
rm -rf "$work" && mkdir -p "$work/initramfs/bin" "$work/initramfs/lib/modules" "$work/out"
cp "$cache/root/bin/busybox" "$work/initramfs/bin/busybox"
for m in can-dev vcan can can-raw virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev \
         virtio_pci 9pnet 9pnet_virtio netfs fscache 9p sch_tbf; do
  f=$(find "$moddir" -name "$m.ko" -o -name "$m.ko.xz" | head -1)
  [ -n "$f" ] || fail "module $m not found in $kver"
  cp "$f" "$work/initramfs/lib/modules/"
done
out_dir="$(cd "$work/out" && pwd)"
cat > "$work/initramfs/init" <<EOF
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mkdir -p /proc /sys /dev /host
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev virtio_pci 9pnet \
         9pnet_virtio netfs fscache 9p can-dev vcan can can-raw sch_tbf; do
  insmod /lib/modules/\$m.ko 2>/dev/null
done
if mount -t 9p -o trans=virtio,version=9p2000.L,ro hostroot /host &&
   mount -t 9p -o trans=virtio,version=9p2000.L out /host$out_dir; then
  mount -t proc proc /host/proc; mount -t sysfs sys /host/sys; mount -t devtmpfs dev /host/dev
  mount -t tmpfs run /host/run
  chroot /host /bin/bash $here/$guest_script $bin_dir $here $out_dir \
    > /host$out_dir/guest.log 2>&1
  echo "guest script exit \$?" > /host$out_dir/guest.rc
  sync
else
  echo "GUEST: cannot mount the host root over 9p"
fi
poweroff -f
EOF
chmod +x "$work/initramfs/init"
(cd "$work/initramfs" && find . | cpio -o -H newc 2>/dev/null | gzip -1) > "$work/initramfs.gz"

# 3. Boot. Software emulation (KVM guests hang on this machine); 2 vCPUs so the bridge and
#    cansend/candump run side by side.
echo "qemu test: booting $kver under qemu (-accel ${MW_QEMU_ACCEL:-tcg})" >&2
start=$(date +%s)
timeout "${MW_QEMU_TIMEOUT:-200}" qemu-system-x86_64 -accel "${MW_QEMU_ACCEL:-tcg}" -smp 2 -m 1024 -nographic -no-reboot \
  -kernel "$vmlinuz" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs local,path="$out_dir",mount_tag=out,security_model=none \
  > "$work/console.log" 2>&1 || {
    rc=$?
    tail -30 "$work/console.log" >&2
    # qemu itself refused to start (its own "qemu-system-x86_64: ..." error, within seconds):
    # the only case that is a skip. A timeout or a guest that ran and failed is a failure.
    if [ "$rc" != 124 ] && [ $(( $(date +%s) - start )) -lt 30 ] && [ ! -s "$out_dir/guest.rc" ] &&
       grep -q '^qemu-system-x86_64: ' "$work/console.log"; then
      skip "qemu cannot run here (exit $rc): $(grep '^qemu-system-x86_64: ' "$work/console.log" | head -1)"
    fi
    fail "qemu exited with $rc (timeout ${MW_QEMU_TIMEOUT:-200} s); console log: $work/console.log"
  }
echo "qemu test: guest done in $(( $(date +%s) - start )) s" >&2
[ -s "$out_dir/guest.rc" ] || { tail -40 "$work/console.log" >&2; fail "guest did not run the test script"; }
cat "$out_dir/guest.log" >&2

# 4. Check what the guest recorded.
if [ "$guest_script" = qemu_socketcan_guest.sh ]; then
  /usr/bin/python3 "$here/qemu_socketcan_check.py" "$out_dir"
fi
