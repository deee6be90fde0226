#!/bin/sh
# Runs inside the VM: a SecOC attack test (tests/secoc/attack_test.py) on real SocketCAN. The
# platoon run — 5 greenwave-ecu processes and the host, lockstep, on vcan1 … vcan5 — and the
# attacker process (greenwave-attack) on the same interfaces; candump records vcan1 so the
# attack is seen on the bus. attack_test.py checks: the run completes, no red crossing, no
# collision, no ECU applied a SPaT change, and the ECU counters name the attack.
#   secoc_attack_vcan.sh GREENWAVE GREENWAVE_ATTACK SCENARIO ATTACK OUT_DIR [-- attacker args]
set -eu
here=$(dirname "$0")
. "$here/can_receivers.sh"
gw=$1; atk=$2; scen=$3; attack=$4; out=$5
shift 5
[ "${1:-}" = "--" ] && shift
for k in 1 2 3 4 5; do
  ip link add "vcan$k" type vcan
  ip link set "vcan$k" up
done
before=$(can_receivers vcan1)
candump -r 16777216 -L vcan1 > "$out/candump_vcan1.log" &
cd_pid=$!
wait_for_receiver vcan1 "$before"
rc=0
/usr/bin/python3 "$here/../secoc/attack_test.py" --greenwave "$gw" --attacker "$atk" --scenario "$scen" \
  --attack "$attack" --bus socketcan:vcan --run-timeout-s 700 -- "$@" || rc=$?
sleep 1
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true
# What the kernel saw on vcan1: SPaT (0x400) and its cryptographic PDU SpatAuth0 (0x410) frames.
echo "candump vcan1: $(wc -l < "$out/candump_vcan1.log") frames, SpatLight0 $(grep -c ' 400#' "$out/candump_vcan1.log"), SpatAuth0 $(grep -c ' 410#' "$out/candump_vcan1.log")"
exit "$rc"
