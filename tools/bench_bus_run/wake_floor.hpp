// The machine's floor for a lockstep of N processes: what a tick costs when each of N child
// processes is woken once per tick and does nothing but say it is done, the last one waking
// the parent. Two hand-offs: one FUTEX_WAKE per process per tick (a futex word each), and one
// FUTEX_WAKE(INT_MAX) per tick on a word all of them wait on. A ubus run cannot be faster than
// its floor, whatever the code between the wake-ups does (docs/throughput.md "The floor").
#pragma once

struct WakeFloor {
  bool ok = false;
  double wall_us_per_tick = 0;
  double cpu_us_per_tick = 0;  // parent and children, user + system
};

// n processes, `ticks` ticks; broadcast: one wake per tick for all, else one per process.
WakeFloor measure_wake_floor(int n, long ticks, bool broadcast);
