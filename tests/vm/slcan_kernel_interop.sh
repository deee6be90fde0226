#!/bin/sh
# Runs inside the VM (tools/vm/run_in_vm.sh): greenwave's slcan: backend against the Linux slcan
# driver. tests/slcan/pty_relay.py joins two ptys like a null-modem cable; slcand (can-utils)
# puts the slcan line discipline on one (slcan0 appears), greenwave-trace opens the other as
# slcan:<pty>. (1) frames sent with cansend on slcan0 must all reach greenwave-trace record;
# (2) frames greenwave-trace replay sends must all appear in candump slcan0 — each exactly the
# reference frames (ID, flags, DLC, data), in order.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/can_receivers.sh"
trace=$1; ref=$2; out=$3
if ! modprobe slcan 2>"$out/modprobe.err"; then
  echo "slcan interop: the VM kernel $(uname -r) has no slcan module: $(cat "$out/modprobe.err")" >&2
  exit 3
fi
# The VM's init mounts devtmpfs but no devpts: ptys need one on /dev/pts.
if ! grep -q " /dev/pts devpts " /proc/mounts; then
  mkdir -p /dev/pts
  mount -t devpts -o gid=5,mode=620 devpts /dev/pts
fi
frames() { sed -E 's/^\([0-9.]+\) [^ ]+ //' "$1"; }
frames "$ref" > "$out/expected.txt"
n=$(wc -l < "$out/expected.txt")

rm -f "$out/ptys"
/usr/bin/python3 "$here/../slcan/pty_relay.py" "$out/ptys" &
relay=$!
i=0
while [ ! -s "$out/ptys" ]; do i=$((i + 1)); [ $i -le 600 ] || { echo "no ptys from the relay" >&2; exit 1; }; sleep 0.1; done
kernel_tty=$(sed -n 1p "$out/ptys")
gw_tty=$(sed -n 2p "$out/ptys")
slcand -o -s6 -F "$kernel_tty" slcan0 &
slcand_pid=$!
cleanup() { kill "$slcand_pid" "$relay" 2>/dev/null || true; }
trap cleanup EXIT
i=0
until ip link show slcan0 >/dev/null 2>&1; do i=$((i + 1)); [ $i -le 600 ] || { echo "slcand made no slcan0" >&2; exit 1; }; sleep 0.1; done
ip link set slcan0 up

# (1) cansend slcan0 -> greenwave-trace record. Lines sent before record has opened its pty wait
# in the pty; the port reads them only after its open sequence, so none is lost.
"$trace" record --bus "slcan:$gw_tty" --count "$n" --seconds 120 "$out/greenwave.log" &
rec_pid=$!
while read -r f; do cansend slcan0 "$f"; done < "$out/expected.txt"
wait "$rec_pid"
frames "$out/greenwave.log" > "$out/got_greenwave.txt"
diff -u "$out/expected.txt" "$out/got_greenwave.txt"

# (2) greenwave-trace replay -> candump slcan0
before=$(can_receivers slcan0)
candump -L slcan0 > "$out/candump.log" &
cd_pid=$!
wait_for_receiver slcan0 "$before"
"$trace" replay --fast --bus "slcan:$gw_tty" "$ref"
i=0
while [ "$(wc -l < "$out/candump.log")" -lt "$n" ]; do
  i=$((i + 1)); [ $i -le 600 ] || break; sleep 0.1
done
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true
frames "$out/candump.log" > "$out/got_candump.txt"
diff -u "$out/expected.txt" "$out/got_candump.txt"
echo "slcan kernel interop: $n frames identical both ways (cansend -> greenwave, greenwave -> candump)"
