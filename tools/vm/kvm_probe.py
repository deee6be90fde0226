#!/usr/bin/python3
"""Can KVM run a guest on this machine? Runs the smallest possible guest through the KVM API
(Documentation/virt/kvm/api.rst): a VM, 64 KiB of guest memory at the x86 reset vector
(0xffff0000, where a vCPU starts: CS base 0xffff0000, IP 0xfff0) filled with HLT (0xf4), one
vCPU, one KVM_RUN, which must come back with exit reason KVM_EXIT_HLT.

    kvm_probe.py [DEVICE]        DEVICE: default /dev/kvm

Exit 0 and "ok" when the guest halted; exit 1 and one line naming the step that failed. A KVM
that hangs in KVM_RUN hangs this probe too: run it under `timeout` (tools/vm/run_in_vm.sh does).
"""

import ctypes
import fcntl
import mmap
import os
import struct
import sys

# ioctl numbers (linux/kvm.h): _IO(KVMIO, n) = 0xAE00 | n; KVM_SET_USER_MEMORY_REGION is
# _IOW(KVMIO, 0x46, struct kvm_userspace_memory_region), a 32-byte struct.
KVM_GET_API_VERSION = 0xAE00
KVM_CREATE_VM = 0xAE01
KVM_GET_VCPU_MMAP_SIZE = 0xAE04
KVM_CREATE_VCPU = 0xAE41
KVM_SET_USER_MEMORY_REGION = 0x4020AE46
KVM_RUN = 0xAE80
KVM_API_VERSION = 12  # the stable API since Linux 2.6.22
KVM_EXIT_HLT = 5
RESET_BASE = 0xFFFF0000
GUEST_BYTES = 0x10000
HLT = 0xF4
# struct kvm_run: __u8 request_interrupt_window, immediate_exit, padding1[6]; __u32 exit_reason
EXIT_REASON_OFFSET = 8


def probe(device):
    step = f"open {device}"
    try:
        kvm = os.open(device, os.O_RDWR | os.O_CLOEXEC)
        step = "KVM_GET_API_VERSION"
        version = fcntl.ioctl(kvm, KVM_GET_API_VERSION, 0)
        if version != KVM_API_VERSION:
            return f"{device}: KVM API version {version}, expected {KVM_API_VERSION}"
        step = "KVM_CREATE_VM"
        vm = fcntl.ioctl(kvm, KVM_CREATE_VM, 0)
        step = "guest memory"
        mem = mmap.mmap(-1, GUEST_BYTES, mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS, mmap.PROT_READ | mmap.PROT_WRITE)
        mem.write(bytes([HLT]) * GUEST_BYTES)
        addr = ctypes.addressof(ctypes.c_char.from_buffer(mem))
        step = "KVM_SET_USER_MEMORY_REGION"
        fcntl.ioctl(vm, KVM_SET_USER_MEMORY_REGION, struct.pack("=IIQQQ", 0, 0, RESET_BASE, GUEST_BYTES, addr))
        step = "KVM_CREATE_VCPU"
        vcpu = fcntl.ioctl(vm, KVM_CREATE_VCPU, 0)
        step = "KVM_GET_VCPU_MMAP_SIZE"
        run_size = fcntl.ioctl(kvm, KVM_GET_VCPU_MMAP_SIZE, 0)
        run = mmap.mmap(vcpu, run_size, mmap.MAP_SHARED, mmap.PROT_READ | mmap.PROT_WRITE)
        step = "KVM_RUN"
        fcntl.ioctl(vcpu, KVM_RUN, 0)
        reason = struct.unpack_from("=I", run, EXIT_REASON_OFFSET)[0]
        if reason != KVM_EXIT_HLT:
            return f"{device}: the probe guest stopped with KVM exit reason {reason}, not HLT ({KVM_EXIT_HLT})"
        return ""
    except OSError as e:
        return f"{device}: {step} failed: {e.strerror or e}"


def main():
    device = sys.argv[1] if len(sys.argv) > 1 else "/dev/kvm"
    why = probe(device)
    print(why or "ok")
    return 1 if why else 0


if __name__ == "__main__":
    sys.exit(main())
