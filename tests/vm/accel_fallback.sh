#!/bin/sh
# run_in_vm.sh picks KVM only where KVM runs a guest, and falls back to TCG with one line
# saying why.
#   accel_fallback.sh probe   the choice alone (run_in_vm.sh --probe, no boot): a device that is
#                             absent, one without vmx/svm in the CPU flags, one that is not KVM
#                             (the API probe fails), and GREENWAVE_VM_ACCEL=tcg
#   accel_fallback.sh boot    a KVM attempt whose guest does not reach its init in time (acted
#                             out by TCG with a 1 s limit, which boots in ≈ 8 s): the VM boots
#                             again under TCG, runs the command (vcan0 up), and its exit code
#                             comes back
set -u
vm="$(dirname "$0")/../../tools/vm/run_in_vm.sh"
tmp=$(mktemp -d /tmp/gw-accel.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {  # name, expected stdout line, expected stderr text, env assignments...
  name=$1 want_out=$2 want_err=$3
  shift 3
  env "$@" "$vm" --probe > "$tmp/out" 2> "$tmp/err"
  rc=$?
  if [ $rc -ne 0 ] || ! grep -qxF "$want_out" "$tmp/out" || ! grep -qF "$want_err" "$tmp/err" ||
     [ "$(wc -l < "$tmp/err")" -ne 1 ]; then
    echo "FAIL $name: exit $rc, stdout '$(cat "$tmp/out")', stderr '$(cat "$tmp/err")'"
    echo "     expected '$want_out' and one line containing '$want_err'"
    fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$tmp/err")"
  fi
}

case "${1:-}" in
  probe)
    : > "$tmp/notkvm"
    printf 'processor\t: 0\nflags\t\t: fpu sse sse2 hypervisor\n' > "$tmp/cpuinfo-plain"
    printf 'processor\t: 0\nflags\t\t: fpu vmx sse sse2\n' > "$tmp/cpuinfo-vmx"
    check "device absent" "accel tcg" "$tmp/none is absent" GREENWAVE_VM_KVM_DEVICE="$tmp/none"
    check "no vmx/svm" "accel tcg" "shows neither vmx nor svm" GREENWAVE_VM_KVM_DEVICE="$tmp/notkvm" \
      GREENWAVE_VM_CPUINFO="$tmp/cpuinfo-plain"
    check "not a KVM device" "accel tcg" "$tmp/notkvm: KVM_GET_API_VERSION failed" \
      GREENWAVE_VM_KVM_DEVICE="$tmp/notkvm" GREENWAVE_VM_CPUINFO="$tmp/cpuinfo-vmx"
    check "forced tcg" "accel tcg" "GREENWAVE_VM_ACCEL=tcg" GREENWAVE_VM_ACCEL=tcg
    ;;
  boot)
    GREENWAVE_VM_ACCEL=kvm GREENWAVE_VM_KVM_ACCEL=tcg GREENWAVE_VM_KVM_BOOT_S=1 "$vm" --timeout 500 -- /bin/sh -c \
      'ip link add dev vcan0 type vcan && ip link set vcan0 up && ip -br link show vcan0 && exit 7' \
      > "$tmp/out" 2> "$tmp/err"
    rc=$?
    cat "$tmp/out" "$tmp/err"
    [ $rc -eq 3 ] && exit 3  # no qemu or kernel here: skipped
    if [ $rc -ne 7 ]; then echo "FAIL boot: exit $rc, expected the command's 7"; fails=$((fails + 1)); fi
    grep -q '^vcan0 .*UP' "$tmp/out" || { echo "FAIL boot: vcan0 is not up"; fails=$((fails + 1)); }
    grep -qF "under KVM the guest did not reach its init within 1 s" "$tmp/err" &&
      grep -qF "booting again with TCG emulation" "$tmp/err" ||
      { echo "FAIL boot: no fallback notice"; fails=$((fails + 1)); }
    ;;
  *) echo "usage: accel_fallback.sh probe|boot" >&2; exit 2 ;;
esac
[ $fails -eq 0 ] && echo "all ok"
[ $fails -eq 0 ]
