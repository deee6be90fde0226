#!/bin/sh
# Runs inside the VM (tools/vm/run_in_vm.sh): greenwave's SocketCAN backend carries CAN FD on a
# real FD-capable vcan (MTU 72: canfd_frame through CAN_RAW_FD_FRAMES), checked against can-utils.
# (1) greenwave-trace replays a log of CAN FD frames (0 … 64 bytes, BRS, ESI, both, neither,
# 11- and 29-bit IDs) mixed with classic ones onto vcan0 while candump records it: candump
# shows each CAN FD frame with "##", and the capture holds exactly the reference frames (ID,
# flags, length, data), in order; (2) canplayer plays the log while greenwave-trace records
# it, same check; (3) on a classic vcan (MTU 16) the backend refuses the CAN FD frames
# (counted, exit 1) and still sends the classic ones.
#   canfd_candump_interop.sh GREENWAVE_TRACE REFERENCE_LOG OUT_DIR
set -eu
. "$(dirname "$0")/can_receivers.sh"
trace=$1; ref=$2; out=$3
ip link add vcan0 type vcan
ip link set vcan0 mtu 72
ip link set vcan0 up
ip link add vcan1 type vcan
ip link set vcan1 mtu 16  # a classic interface (vcan defaults to CANFD_MTU)
ip link set vcan1 up
# "(ts) iface ID##<flags><data>" -> "ID##<flags><data>", with CANFD_FDF (0x04) cleared from
# the flags digit: greenwave writes it (as can-utils >= 2023 does), can-utils 2020.11 prints
# the flags the kernel hands it.
frames() {
  sed -E 's/^\([0-9.]+\) [^ ]+ //' "$1" | /usr/bin/python3 -c '
import sys
for line in sys.stdin:
    line = line.strip()
    if "##" in line:
        head, rest = line.split("##")
        line = f"{head}##{int(rest[0], 16) & ~4:X}{rest[1:]}"
    print(line)'
}
frames "$ref" > "$out/expected.txt"
fd_frames=$(grep -c '##' "$out/expected.txt")
all_frames=$(wc -l < "$out/expected.txt")

before=$(can_receivers vcan0)
candump -L vcan0 > "$out/candump.log" &
cd_pid=$!
wait_for_receiver vcan0 "$before"
"$trace" replay --fast --bus socketcan:vcan0 "$ref"
sleep 1  # vcan delivers at once; candump writes its last lines
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true
frames "$out/candump.log" > "$out/got_candump.txt"
diff -u "$out/expected.txt" "$out/got_candump.txt"
[ "$(grep -c '##' "$out/candump.log")" -eq "$fd_frames" ] \
  || { echo "canfd interop: candump does not show the $fd_frames CAN FD frames with ##" >&2; exit 1; }

before=$(can_receivers vcan0)
"$trace" record --bus socketcan:vcan0 --count "$all_frames" --seconds 120 "$out/greenwave.log" &
rec_pid=$!
wait_for_receiver vcan0 "$before"
canplayer -I "$ref" vcan0=fd0
wait "$rec_pid"
frames "$out/greenwave.log" > "$out/got_greenwave.txt"
diff -u "$out/expected.txt" "$out/got_greenwave.txt"

rc=0
"$trace" replay --fast --bus socketcan:vcan1 "$ref" 2> "$out/classic.err" || rc=$?
cat "$out/classic.err"
[ "$rc" -ne 0 ] && grep -q "replayed $((all_frames - fd_frames)) frame(s) onto socketcan:vcan1, $fd_frames failed to send" "$out/classic.err" \
  || { echo "canfd interop: a classic vcan did not refuse exactly the CAN FD frames (exit $rc)" >&2; exit 1; }
echo "canfd interop: $all_frames frames ($fd_frames CAN FD, shown by candump with ##) identical both ways on vcan0 (MTU 72); vcan1 (MTU 16) refused the $fd_frames CAN FD frames"
