#!/usr/bin/env bash
# Runs a command on real SocketCAN inside a small VM, for hosts whose kernel has no CAN
# (CI, containers). qemu-system-x86_64 boots Debian's stock kernel (linux-image-amd64, which
# ships can.ko, can-raw.ko, can-dev.ko, vcan.ko, can-isotp.ko) with a busybox initramfs; the
# host's root file system is shared read-only over virtio-9p and the command runs chrooted in
# it, so it sees the same binaries, libraries and repository paths as the host. The host's /tmp
# is shared read-write (a checkout or build there stays visible, and tests can write temp
# files), and so is an output folder, at the same path. KVM is used when /dev/kvm exists, TCG otherwise.
#
#   tools/vm/run_in_vm.sh [--timeout SECONDS] [--out DIR] -- COMMAND...
#
# The command runs with cwd = the current directory, in /bin/sh -c. Its exit code becomes this
# script's; 124 on timeout; 3 when the VM itself could not start (message names what is missing).
set -euo pipefail

timeout_s=600
out_dir=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --timeout) timeout_s=$2; shift 2 ;;
    --out) out_dir=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "run_in_vm: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "run_in_vm: no command given" >&2; exit 2; }

kernel=$(ls /boot/vmlinuz-* 2>/dev/null | sort -V | tail -n 1 || true)
[[ -n "$kernel" ]] || { echo "run_in_vm: no kernel in /boot (install linux-image-amd64: GREENWAVE_WITH_VM=1 tools/bootstrap)" >&2; exit 3; }
kver=${kernel#/boot/vmlinuz-}
moddir=/lib/modules/$kver
[[ -d $moddir ]] || { echo "run_in_vm: $moddir missing" >&2; exit 3; }
command -v qemu-system-x86_64 >/dev/null || { echo "run_in_vm: qemu-system-x86_64 missing (qemu-system-x86)" >&2; exit 3; }
[[ -x /bin/busybox ]] || { echo "run_in_vm: /bin/busybox missing (busybox-static)" >&2; exit 3; }

work=$(mktemp -d /tmp/gw-vm.XXXXXX)
trap 'rm -rf "$work"' EXIT
out_dir=${out_dir:-$work/out}
mkdir -p "$out_dir"
out_dir=$(cd "$out_dir" && pwd)

# --- initramfs: busybox, the modules (with their dependencies, in load order), /init -------
root=$work/initramfs
mkdir -p "$root"/{bin,proc,sys,dev,host,modules}
cp /bin/busybox "$root/bin/busybox"
wanted="virtio_pci 9pnet_virtio 9p can can-raw can-dev vcan can-isotp"
order=()
resolve() {  # depth-first over modules.dep so dependencies load first
  local name=$1 line path dep
  line=$(grep -E "(^|/)${name//-/[-_]}\.ko(\.[a-z]+)?:" "$moddir/modules.dep" | head -n 1 || true)
  if [[ -z "$line" ]]; then
    # built into this kernel (modules.builtin) needs no loading
    grep -qE "/${name//-/[-_]}\.ko$" "$moddir/modules.builtin" 2>/dev/null && return 0
    echo "run_in_vm: module $name not found for $kver" >&2; exit 3
  fi
  path=${line%%:*}
  for dep in ${line#*:}; do resolve "$(basename "$dep" | sed -E 's/\.ko(\.[a-z]+)?$//')"; done
  for seen in "${order[@]:-}"; do [[ "$seen" == "$path" ]] && return 0; done
  order+=("$path")
}
for m in $wanted; do resolve "$m"; done
: > "$root/modules.order"
for p in "${order[@]}"; do
  f=$(basename "$p")
  case "$f" in
    *.xz) xz -dc "$moddir/$p" > "$root/modules/${f%.xz}"; f=${f%.xz} ;;
    *.zst) zstd -dcq "$moddir/$p" > "$root/modules/${f%.zst}"; f=${f%.zst} ;;
    *) cp "$moddir/$p" "$root/modules/$f" ;;
  esac
  echo "$f" >> "$root/modules.order"
done

cwd=$(pwd)
{
  echo "#!/bin/sh"
  echo "cd '$cwd' || exit 125"
  printf '%q ' "$@"
  echo
} > "$out_dir/.vm_command.sh"

cat > "$root/init" <<INIT
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in \$(cat /modules.order); do insmod /modules/\$m || echo "vm: insmod \$m failed"; done
mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 hostroot /host || { echo "vm: cannot mount host root"; poweroff -f; }
mount -t proc proc /host/proc; mount -t sysfs sys /host/sys; mount -t devtmpfs dev /host/dev
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 hosttmp /host/tmp || mount -t tmpfs tmp /host/tmp
mkdir -p /host/dev/shm; mount -t tmpfs shm /host/dev/shm
mkdir -p /host$out_dir 2>/dev/null; mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 outdir /host$out_dir
ip link set lo up
echo "GW_VM_READY kernel \$(uname -r)"
chroot /host /bin/sh $out_dir/.vm_command.sh
echo "GW_VM_EXIT=\$?"
sync
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initramfs.gz"

accel="-accel tcg,thread=multi"
[[ -w /dev/kvm ]] && accel="-accel kvm"
log=$work/console.log
set +e
timeout "$timeout_s" qemu-system-x86_64 $accel -m 2048 -smp 2 -nographic -no-reboot \
  -kernel "$kernel" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 quiet panic=-1 loglevel=3" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs local,path=/tmp,mount_tag=hosttmp,security_model=none,multidevs=remap \
  -virtfs local,path="$out_dir",mount_tag=outdir,security_model=none \
  -nic none < /dev/null 2>&1 | tee "$log" | awk '/GW_VM_READY/ && !on {on = 1; $0 = substr($0, index($0, "GW_VM_READY"))} on && !/^GW_VM_EXIT=/ {sub(/\r$/, ""); print; fflush()}'
qrc=${PIPESTATUS[0]}
set -e
[[ $qrc -eq 124 ]] && { echo "run_in_vm: timed out after ${timeout_s}s" >&2; exit 124; }
rc=$(sed -n 's/^GW_VM_EXIT=\([0-9]*\).*/\1/p' "$log" | tail -n 1)
[[ -n "$rc" ]] || { echo "run_in_vm: the VM ended without running the command (qemu exit $qrc); console:" >&2; tail -n 30 "$log" >&2; exit 3; }
exit "$rc"
