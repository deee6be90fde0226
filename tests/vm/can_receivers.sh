# Sourced by the VM test scripts: wait for a CAN receiver to be listening instead of sleeping
# a guessed time (under TCG a process can take seconds to start). The kernel lists every
# registered receiver — raw sockets, can-isotp sockets — per interface in its receive lists
# /proc/net/can/rcvlist_{all,fil,inv,sff,eff,err} (which list depends on the filter).

# Number of receivers registered on interface $1.
can_receivers() {
  n=$(cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c " $1 ") || true
  echo "${n:-0}"
}

# Waits up to 120 s until interface $1 has more receivers than $2 (a count taken before the
# receiver was started); fails with a message otherwise.
wait_for_receiver() {
  i=0
  while [ "$(can_receivers "$1")" -le "$2" ]; do
    i=$((i + 1))
    if [ "$i" -gt 1200 ]; then
      echo "no new CAN receiver on $1 within 120 s" >&2
      return 1
    fi
    sleep 0.1
  done
}
