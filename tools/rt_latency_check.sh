#!/usr/bin/env bash
# Can this machine hold the ECU's 10 ms deadlines? Measures the scheduling latency a
# real-time process sees here with cyclictest (rt-tests, the standard tool): one SCHED_FIFO
# thread per CPU, pinned, memory locked, woken every 1 ms, for SECONDS (default 60). A
# wake-up later than one control period (10 ms) is a deadline miss that no ECU code can
# avoid; the summary gives their rate, to hold against `deadline misses (late start …)`
# in greenwave-ecu's stats line. Prints figures, asserts nothing.
#   tools/rt_latency_check.sh [SECONDS]
set -euo pipefail
secs="${1:-60}"
command -v cyclictest >/dev/null || { echo "rt_latency_check: cyclictest not found (Debian package rt-tests; tools/bootstrap installs it)" >&2; exit 2; }
cpus=$(nproc)
hist=$(mktemp)
trap 'rm -f "$hist"' EXIT
# -h 40000: latency histogram in µs up to 40 ms (beyond: counted as overflows).
policy="SCHED_FIFO 90"
if ! cyclictest -m -p 90 -t "$cpus" -a -i 1000 -D "$secs" -q -h 40000 >"$hist" 2>/dev/null; then
  # Without CAP_SYS_NICE / a memlock limit: what a greenwave-ecu without privileges gets.
  policy="SCHED_OTHER (SCHED_FIFO not permitted)"
  cyclictest -t "$cpus" -a -i 1000 -D "$secs" -q -h 40000 >"$hist" 2>/dev/null || {
    echo "rt_latency_check: cyclictest failed" >&2
    exit 2
  }
fi
awk -v secs="$secs" -v cpus="$cpus" -v policy="$policy" '
  /^# Max Latencies:/ { for (i = 4; i <= NF; i++) max[i - 3] = $i + 0 }
  /^# Avg Latencies:/ { for (i = 4; i <= NF; i++) avg[i - 3] = $i + 0 }
  /^# Histogram Overflows:/ { for (i = 4; i <= NF; i++) ovf[i - 3] = $i + 0 }
  !/^#/ && NF > 1 {
    for (c = 1; c <= cpus; c++) {
      n = $(c + 1) + 0; total[c] += n
      if ($1 + 0 >= 1000) over1[c] += n
      if ($1 + 0 >= 10000) over10[c] += n
    }
  }
  END {
    printf "rt_latency_check: %d s, %d CPU(s), %s, 1 ms period\n", secs, cpus, policy
    printf "%5s %10s %10s %10s %12s %14s\n", "cpu", "samples", "avg [us]", "max [us]", ">= 1 ms", ">= 10 ms"
    for (c = 1; c <= cpus; c++) {
      o10 = over10[c] + ovf[c]
      printf "%5d %10d %10d %10d %12d %14d\n", c - 1, total[c], avg[c], max[c], over1[c] + ovf[c], o10
      all10 += o10
    }
    printf "wake-ups >= one control period (10 ms) late: %d in %d s = %.1f per minute per CPU\n",
           all10, secs, all10 * 60.0 / secs / cpus
    if (all10 > 0) print "=> a real-time run here will show deadline misses (late start) that no ECU code can avoid"
    else print "=> no wake-up reached a control period: deadline misses in a run here are the ECU'\''s own"
  }' "$hist"
