#!/bin/sh
# Runs inside the VM: greenwave's firmware ISO-TP against the Linux kernel's can-isotp module
# (can-utils isotpsend / isotprecv) on a real vcan, both directions, for a single frame and a
# 4000-byte multi-frame PDU (can-utils 2020.11 handles PDUs up to 4095 bytes), with the
# receiver announcing block size 8 and STmin 5 ms to exercise flow control.
set -eu
. "$(dirname "$0")/can_receivers.sh"
tool=$1; out=$2
ip link add vcan0 type vcan
ip link set vcan0 up
payload() { i=0; while [ $i -lt "$1" ]; do printf '%02X ' $(( (i * 7 + 3) % 256 )); i=$((i + 1)); done; echo; }
for n in 7 4000; do
  payload $n > "$out/p$n.hex"
  # kernel sends, greenwave receives
  before=$(can_receivers vcan0)
  "$tool" recv --bus socketcan:vcan0 --tx 0x603 --rx 0x602 --block-size 8 --stmin 5 > "$out/g$n.hex" &
  pid=$!
  wait_for_receiver vcan0 "$before"
  isotpsend -s 602 -d 603 vcan0 < "$out/p$n.hex"
  wait $pid
  [ "$(tr -s ' \n' ' ' < "$out/g$n.hex" | sed 's/ $//')" = "$(tr -s ' \n' ' ' < "$out/p$n.hex" | sed 's/ $//')" ] \
    || { echo "isotp interop: kernel -> greenwave, $n bytes differ" >&2; exit 1; }
  # greenwave sends, kernel receives
  before=$(can_receivers vcan0)
  isotprecv -s 603 -d 602 -b 8 -m 5 vcan0 > "$out/k$n.hex" &
  pid=$!
  wait_for_receiver vcan0 "$before"
  "$tool" send --bus socketcan:vcan0 --tx 0x602 --rx 0x603 < "$out/p$n.hex"
  wait $pid
  [ "$(tr -s ' \n' ' ' < "$out/k$n.hex" | sed 's/ $//')" = "$(tr -s ' \n' ' ' < "$out/p$n.hex" | sed 's/ $//')" ] \
    || { echo "isotp interop: greenwave -> kernel, $n bytes differ" >&2; exit 1; }
  echo "isotp interop: $n bytes identical both ways"
done
