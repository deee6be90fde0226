#!/usr/bin/env bash
# Runs a command on real SocketCAN inside a small VM, for hosts whose kernel has no CAN
# (CI, containers). qemu-system-x86_64 boots Debian's stock kernel (linux-image-amd64, which
# ships can.ko, can-raw.ko, can-dev.ko, vcan.ko, can-isotp.ko) with a busybox initramfs; the
# host's root file system is shared read-only over virtio-9p and the command runs chrooted in
# it, so it sees the same binaries, libraries and repository paths as the host. The host's /tmp
# is shared read-write (a checkout or build there stays visible, and tests can write temp
# files), and so is an output folder, at the same path.
#
#   tools/vm/run_in_vm.sh [--timeout SECONDS] [--out DIR] -- COMMAND...
#   tools/vm/run_in_vm.sh --probe      prints the accelerator it would use ("accel kvm|tcg"), exits 0
#
# The command runs with cwd = the current directory, in /bin/sh -c. Its exit code becomes this
# script's; 124 on timeout; 3 when the VM itself could not start (message names what is missing).
#
# Accelerator: KVM only where it runs a guest, TCG emulation otherwise, with one line on stderr
# saying why. KVM must pass, in order: the device is readable and writable; the CPU flags show
# vmx or svm; tools/vm/kvm_probe.py runs a one-instruction guest through the KVM API (within
# 10 s); and the VM's own boot reaches its init within GREENWAVE_VM_KVM_BOOT_S (default 60 s;
# under KVM it takes 1-2 s, under TCG ≈ 8 s). A KVM boot that does not is stopped and the VM
# boots again under TCG, in what is left of --timeout. Environment:
#   GREENWAVE_VM_ACCEL       auto (default) | tcg (never KVM) | kvm (no probes, the boot check stays)
#   GREENWAVE_VM_KVM_DEVICE  the device probed (default /dev/kvm)
#   GREENWAVE_VM_CPUINFO     the CPU flags read (default /proc/cpuinfo)
#   GREENWAVE_VM_KVM_BOOT_S  how long a KVM boot may take to reach init
#   GREENWAVE_VM_KVM_ACCEL   qemu's -accel value for the KVM attempt (default kvm; the tests set
#                            tcg to act out a KVM whose guest does not boot in time)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
timeout_s=600
out_dir=""
probe_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --timeout) timeout_s=$2; shift 2 ;;
    --out) out_dir=$2; shift 2 ;;
    --probe) probe_only=1; shift ;;
    --) shift; break ;;
    *) echo "run_in_vm: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $probe_only -eq 1 || $# -gt 0 ]] || { echo "run_in_vm: no command given" >&2; exit 2; }
[[ $timeout_s =~ ^[0-9]+$ && $timeout_s -gt 0 ]] || { echo "run_in_vm: --timeout must be a whole number of seconds > 0, not '$timeout_s'" >&2; exit 2; }
kvm_boot_s=${GREENWAVE_VM_KVM_BOOT_S:-60}
[[ $kvm_boot_s =~ ^[0-9]+$ && $kvm_boot_s -gt 0 ]] || { echo "run_in_vm: GREENWAVE_VM_KVM_BOOT_S must be a whole number of seconds > 0, not '$kvm_boot_s'" >&2; exit 2; }

# "" when KVM may be tried, else why not (one line).
kvm_refusal() {
  local dev=${GREENWAVE_VM_KVM_DEVICE:-/dev/kvm} cpuinfo=${GREENWAVE_VM_CPUINFO:-/proc/cpuinfo} why
  [[ -e $dev ]] || { echo "$dev is absent"; return; }
  [[ -r $dev && -w $dev ]] || { echo "$dev is not readable and writable by this user"; return; }
  grep -qwE 'vmx|svm' "$cpuinfo" 2>/dev/null || { echo "$dev exists, but $cpuinfo shows neither vmx nor svm"; return; }
  why=$(timeout 10 /usr/bin/python3 "$here/kvm_probe.py" "$dev" 2>&1) && return
  echo "${why:-$dev: the KVM probe guest did not halt within 10 s}"
}

case ${GREENWAVE_VM_ACCEL:-auto} in
  tcg) accel=tcg; accel_why="GREENWAVE_VM_ACCEL=tcg" ;;
  kvm) accel=kvm; accel_why="" ;;
  auto) accel_why=$(kvm_refusal); [[ -z $accel_why ]] && accel=kvm || accel=tcg ;;
  *) echo "run_in_vm: GREENWAVE_VM_ACCEL must be auto, kvm or tcg, not '${GREENWAVE_VM_ACCEL}'" >&2; exit 2 ;;
esac
[[ $accel == tcg ]] && echo "run_in_vm: using TCG emulation, not KVM: $accel_why" >&2
if [[ $probe_only -eq 1 ]]; then
  echo "accel $accel"
  exit 0
fi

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

# Boots the VM with qemu's -accel $1, at most $2 s, its console in $3; streams the command's
# output (from the ready marker on) to stdout. With $4 > 0 it gives up when the guest has not
# reached its init after $4 s (status 200) or qemu ended before that (201): the KVM attempt.
boot() {
  local accel_opt=$1 limit=$2 clog=$3 ready_s=$4 qpid tpid t0 rc
  : > "$clog"
  timeout "$limit" qemu-system-x86_64 -accel "$accel_opt" -m 2048 -smp 2 -nographic -no-reboot \
    -kernel "$kernel" -initrd "$work/initramfs.gz" \
    -append "console=ttyS0 quiet panic=-1 loglevel=3" \
    -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
    -virtfs local,path=/tmp,mount_tag=hosttmp,security_model=none,multidevs=remap \
    -virtfs local,path="$out_dir",mount_tag=outdir,security_model=none \
    -nic none < /dev/null > "$clog" 2>&1 &
  qpid=$!
  tail -n +1 -f --pid="$qpid" "$clog" | awk '/GW_VM_READY/ && !on {on = 1; $0 = substr($0, index($0, "GW_VM_READY"))} on && !/^GW_VM_EXIT=/ {sub(/\r$/, ""); print; fflush()}' &
  tpid=$!
  if (( ready_s > 0 )); then
    t0=$SECONDS
    while ! grep -q GW_VM_READY "$clog"; do
      if ! kill -0 "$qpid" 2>/dev/null; then
        wait "$qpid"; rc=$?; wait "$tpid"
        grep -q GW_VM_READY "$clog" && return "$rc"  # it booted, ran the command and ended
        return 201
      fi
      if (( SECONDS - t0 >= ready_s )); then
        kill "$qpid" 2>/dev/null; wait "$qpid"; wait "$tpid"
        return 200
      fi
      sleep 0.2
    done
  fi
  wait "$qpid"; rc=$?
  wait "$tpid"
  return "$rc"
}

log=$work/console.log
t_start=$SECONDS
set +e
qrc=200
if [[ $accel == kvm ]]; then
  boot "${GREENWAVE_VM_KVM_ACCEL:-kvm}" "$timeout_s" "$work/console-kvm.log" "$kvm_boot_s"
  qrc=$?
  if [[ $qrc -eq 200 || $qrc -eq 201 ]]; then
    last=$(tr -d '\r' < "$work/console-kvm.log" | grep -v '^[[:space:]]*$' | tail -n 1 | cut -c1-120)
    [[ $qrc -eq 200 ]] && what="the guest did not reach its init within ${kvm_boot_s} s" || what="qemu ended before the guest reached its init"
    echo "run_in_vm: under KVM $what${last:+ (last console line: $last)}; booting again with TCG emulation" >&2
    qrc=200
  else
    log=$work/console-kvm.log
  fi
fi
if [[ $qrc -eq 200 ]]; then
  left=$(( timeout_s - (SECONDS - t_start) ))
  (( left > 0 )) || left=1
  boot tcg,thread=multi "$left" "$log" 0
  qrc=$?
fi
set -e
[[ $qrc -eq 124 ]] && { echo "run_in_vm: timed out after ${timeout_s}s" >&2; exit 124; }
rc=$(sed -n 's/^GW_VM_EXIT=\([0-9]*\).*/\1/p' "$log" | tail -n 1)
[[ -n "$rc" ]] || { echo "run_in_vm: the VM ended without running the command (qemu exit $qrc); console:" >&2; tail -n 30 "$log" >&2; exit 3; }
exit "$rc"
