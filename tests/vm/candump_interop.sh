#!/bin/sh
# Runs inside the VM (tools/vm/run_in_vm.sh): greenwave's SocketCAN backend against can-utils on
# a real vcan. (1) greenwave-trace replays a log onto vcan0 while can-utils candump records
# it; (2) can-utils canplayer plays the log while greenwave-trace records it. Both captures
# must hold exactly the reference frames (ID, flags, DLC, data), in order.
set -eu
. "$(dirname "$0")/can_receivers.sh"
trace=$1; ref=$2; out=$3
ip link add vcan0 type vcan
ip link set vcan0 up
frames() { sed -E 's/^\([0-9.]+\) [^ ]+ //' "$1"; }

before=$(can_receivers vcan0)
candump -L vcan0 > "$out/candump.log" &
cd_pid=$!
wait_for_receiver vcan0 "$before"
"$trace" replay --fast --bus socketcan:vcan0 "$ref"
sleep 1  # vcan delivers at once; candump writes its last lines
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true
frames "$ref" > "$out/expected.txt"
frames "$out/candump.log" > "$out/got_candump.txt"
diff -u "$out/expected.txt" "$out/got_candump.txt"

before=$(can_receivers vcan0)
"$trace" record --bus socketcan:vcan0 --count "$(wc -l < "$ref")" --seconds 120 "$out/greenwave.log" &
rec_pid=$!
wait_for_receiver vcan0 "$before"
canplayer -I "$ref" vcan0=gw01
wait "$rec_pid"
frames "$out/greenwave.log" > "$out/got_greenwave.txt"
diff -u "$out/expected.txt" "$out/got_greenwave.txt"
echo "candump interop: $(wc -l < "$out/expected.txt") frames identical both ways"
