#!/bin/sh
# Runs inside the VM: the SocketCAN backend's unit tests on a real vcan0 (classic, MTU 16) and
# vcan1 (CAN FD, MTU 72). Fails if a test skipped (that would mean an interface was not
# usable, i.e. nothing was proved).
set -eu
ip link add vcan0 type vcan
ip link set vcan0 mtu 16  # vcan defaults to CANFD_MTU
ip link add vcan1 type vcan
ip link set vcan1 mtu 72
ip link set vcan0 up
ip link set vcan1 up
log=/tmp/socketcan_test.out
rc=0
"$1" > "$log" 2>&1 || rc=$?
cat "$log"
[ "$rc" -eq 0 ] || { echo "socketcan_live: the tests failed (exit $rc)" >&2; exit 1; }
if grep -q "SKIPPED" "$log"; then echo "socketcan_live: a test skipped on real vcan" >&2; exit 1; fi
