# greenwave-noise-probe: time the machine takes from a running thread, split into what the
# task profiler's "preempted" label sees and what it cannot (docs/profiling.md).
gw_executable(greenwave-noise-probe SOURCES noise_probe.cpp DEPS gw_scheduler Threads::Threads)
