#!/bin/sh
# Runs inside the VM: a SecOC attack test (tests/secoc/attack_test.py) on real SocketCAN. The
# platoon run — 5 greenwave-ecu processes and the host, lockstep, on vcan1 … vcan5 — and the
# attacker process (greenwave-attack) on the same interfaces; candump records the first attacked
# interface (vcan1 by default) so the attack is seen on the bus. attack_test.py checks: the run completes, no red crossing, no
# collision, no ECU applied a SPaT change, and the ECU counters name the attack.
# --channels LIST: attack only those vehicles' channels (attack_test.py), default all.
#   secoc_attack_vcan.sh GREENWAVE GREENWAVE_ATTACK SCENARIO ATTACK OUT_DIR [--channels LIST] [-- attacker args]
set -eu
here=$(dirname "$0")
. "$here/can_receivers.sh"
gw=$1; atk=$2; scen=$3; attack=$4; out=$5
shift 5
channels=
if [ "${1:-}" = "--channels" ]; then channels=$2; shift 2; fi
[ "${1:-}" = "--" ] && shift
seen=vcan${channels:-1}; seen=${seen%%,*}
for k in 1 2 3 4 5; do
  ip link add "vcan$k" type vcan
  ip link set "vcan$k" up
done
before=$(can_receivers "$seen")
log="$out/candump_$seen.log"
candump -r 16777216 -L "$seen" > "$log" &
cd_pid=$!
wait_for_receiver "$seen" "$before"
rc=0
/usr/bin/python3 "$here/../secoc/attack_test.py" --greenwave "$gw" --attacker "$atk" --scenario "$scen" \
  --attack "$attack" --bus socketcan:vcan --run-timeout-s 700 ${channels:+--channels "$channels"} -- "$@" || rc=$?
sleep 1
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true
# What the kernel saw there: SPaT (0x400) and its cryptographic PDU SpatAuth0 (0x410), the
# relayed beacon V2vBeaconRx (0x301) and its V2vAuthRx (0x311).
echo "candump $seen: $(wc -l < "$log") frames, SpatLight0 $(grep -c ' 400#' "$log"), SpatAuth0 $(grep -c ' 410#' "$log"), V2vBeaconRx $(grep -c ' 301#' "$log"), V2vAuthRx $(grep -c ' 311#' "$log")"
exit "$rc"
