#!/usr/bin/python3
"""Throughput of greenwave-trace decode against its peers, in one run on one generated log.

The log is made of real frames: the channel logs of a short lockstep bus run (or any
candump logs given with --from-logs), repeated with shifted timestamps until it holds
--frames frames (default 10^7). Then, on that same file:
  - greenwave-trace decode (text, CSV, JSON lines) to /dev/null;
  - can-utils log2asc (a C peer that parses every line but decodes nothing) to /dev/null;
  - python-can's CanutilsLogReader + python3-canmatrix decode (what a user would script),
    on the first --python-frames frames (it is ~100x slower), rate extrapolated per frame.
Each figure is the best of --repeat runs (wall time; the user+system CPU of that run beside
it: this machine is shared, a wall time far above its CPU time was preempted).
Usage: bench_trace.py --trace BUILD/tools/trace/greenwave-trace --greenwave BUILD/sim_host/cli/greenwave
"""
import argparse
import glob
import os
import re
import resource
import subprocess
import sys
import tempfile
import time


def timed(cmd, stdin_path=None):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with open(stdin_path or os.devnull, "rb") as fin, open(os.devnull, "wb") as fout:
        p = subprocess.run(cmd, stdin=fin, stdout=fout, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return p.returncode, wall, cpu, r1.ru_maxrss, p.stderr.decode(errors="replace")


def best(cmd, repeat, ok_codes=(0,)):
    runs = []
    for _ in range(repeat):
        rc, wall, cpu, rss, err = timed(cmd)
        if rc not in ok_codes:
            sys.exit(f"{' '.join(cmd)}: exit {rc}\n{err[-2000:]}")
        runs.append((wall, cpu))
    return min(runs)


def make_log(path, sources, frames):
    rx = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) (\S+)$")
    base = []
    for s in sources:
        with open(s) as f:
            for line in f:
                m = rx.match(line.rstrip("\n"))
                if m:
                    base.append((int(m[1]) * 1000000 + int(m[2]), m[3], m[4]))
    base.sort(key=lambda x: x[0])
    if not base:
        sys.exit("no frames in the source logs")
    span = base[-1][0] - base[0][0] + 10000
    n = 0
    with open(path, "w") as out:
        k = 0
        while n < frames:
            off = k * span
            chunk = []
            for ts, iface, fr in base:
                if n >= frames:
                    break
                t = ts + off
                chunk.append(f"({t // 1000000}.{t % 1000000:06d}) {iface} {fr}\n")
                n += 1
            out.write("".join(chunk))
            k += 1
    return sorted({b[1] for b in base})


def python_rate(path, dbc, frames):
    code = f"""
import can, canmatrix, canmatrix.formats, itertools, time
db = canmatrix.formats.loadp_flat({dbc!r})
cache = {{}}
t0 = time.perf_counter()
c0 = time.process_time()
n = 0
for msg in itertools.islice(can.CanutilsLogReader({path!r}), {frames}):
    f = cache.get(msg.arbitration_id)
    if f is None:
        f = cache[msg.arbitration_id] = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id))
    if f is not None:
        d = f.decode(bytes(msg.data))
        line = " ".join(f"{{k}}={{v.phys_value}}" for k, v in d.items())
    n += 1
print(n, time.perf_counter() - t0, time.process_time() - c0)
"""
    out = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, check=True).stdout.split()
    return int(out[0]), float(out[1]), float(out[2])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trace", required=True)
    ap.add_argument("--greenwave", help="to make the source logs with a short bus run")
    ap.add_argument("--from-logs", nargs="*", help="candump logs to build the big log from")
    ap.add_argument("--scenario", default=os.path.join(os.path.dirname(__file__), "../../tests/bus_run/short.toml"))
    ap.add_argument("--dbc", default=os.path.join(os.path.dirname(__file__), "../../can_dbc/greenwave.dbc"))
    ap.add_argument("--frames", type=int, default=10_000_000)
    ap.add_argument("--python-frames", type=int, default=200_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--workdir", default=None)
    a = ap.parse_args()
    work = a.workdir or tempfile.mkdtemp(prefix="gw_bench_trace_")
    os.makedirs(work, exist_ok=True)
    sources = a.from_logs
    if not sources:
        if not a.greenwave:
            sys.exit("give --greenwave (a short bus run makes the source logs) or --from-logs")
        run = os.path.join(work, "run")
        subprocess.run([a.greenwave, "run", "--scenario", a.scenario, "--out", run, "--bus", "inproc", "--no-plots"],
                       check=True, capture_output=True)
        sources = sorted(glob.glob(os.path.join(run, "can", "gw*.log")))
    log = os.path.join(work, "big.log")
    t0 = time.perf_counter()
    ifaces = make_log(log, sources, a.frames)
    size = os.path.getsize(log)
    print(f"log: {a.frames} frames, {size / 1e6:.0f} MB, {len(ifaces)} channel(s), made in {time.perf_counter() - t0:.0f} s")
    # Warm the page cache once so that every tool reads from memory.
    timed(["cat", log])
    rows = []
    for name, cmd in [
        ("greenwave-trace decode (text)", [a.trace, "decode", log]),
        ("greenwave-trace decode --format csv", [a.trace, "decode", "--format", "csv", log]),
        ("greenwave-trace decode --format jsonl", [a.trace, "decode", "--format", "jsonl", log]),
        ("log2asc (can-utils, parses only)", ["log2asc", "-I", log, *ifaces]),
    ]:
        wall, cpu = best(cmd, a.repeat)
        rows.append((name, a.frames, wall, cpu))
    runs = [python_rate(log, os.path.abspath(a.dbc), a.python_frames) for _ in range(a.repeat)]
    n, wall, cpu = min(runs, key=lambda r: r[1])
    rows.append(("python-can + canmatrix decode", n, wall, cpu))
    print(f"{'tool':40s} {'frames':>10s} {'wall_s':>8s} {'cpu_s':>8s} {'frames/s':>12s} {'frames/cpu_s':>12s}")
    rate, crate = {}, {}
    for name, n, wall, cpu in rows:
        rate[name], crate[name] = n / wall, n / cpu
        mark = "  (preempted: wall > 1.5 x CPU)" if wall > 1.5 * cpu else ""
        print(f"{name:40s} {n:10d} {wall:8.2f} {cpu:8.2f} {n / wall:12,.0f} {n / cpu:12,.0f}{mark}")
    l2a, py = "log2asc (can-utils, parses only)", "python-can + canmatrix decode"
    for name in list(rate)[:3]:
        print(f"{name}: wall {rate[name] / rate[l2a]:.2f}x log2asc, {rate[name] / rate[py]:.1f}x python; "
              f"CPU {crate[name] / crate[l2a]:.2f}x log2asc, {crate[name] / crate[py]:.1f}x python")
    os.remove(log)


if __name__ == "__main__":
    main()
