#!/bin/sh
# Runs inside the VM: the SocketCAN backend's unit tests on a real vcan0. Fails if a test
# skipped (that would mean vcan0 was not usable, i.e. nothing was proved).
set -eu
ip link add vcan0 type vcan
ip link set vcan0 up
log=/tmp/socketcan_test.out
"$1" 2>&1 | tee "$log"
if grep -q "SKIPPED" "$log"; then echo "socketcan_live: a test skipped on real vcan" >&2; exit 1; fi
