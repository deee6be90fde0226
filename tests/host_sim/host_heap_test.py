#!/usr/bin/python3
"""The host allocates nothing in the run phase of a bus run: greenwave counts the host thread's
allocations from the release to the last tick with the same heap guard as the ECU image
(sim_host/heap_guard) and writes them to bus_report.json run_phase; any allocation fails the
case, naming the first one (size and backtrace). Cases: the in-process transport (the EcuNodes
run on the host thread too, so they are counted as well), V2V latency, jitter and loss (the
relay's in-flight queue reorders beacons), the ubus transport with ECU processes, and a run
without traces (the other side of the trace writer), one drawing the progress line, and one through the fault seam (held, reordered and stale
frames).
  host_heap_test.py --greenwave PATH --ecu-binary PATH --scenario short.toml [--case NAME]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CASES = {
    "inproc": ["--bus", "inproc"],
    "inproc_v2v": ["--bus", "inproc", "--v2v-latency-ms", "20", "--v2v-jitter-ms", "30", "--v2v-loss", "0.1",
                   "--seed", "7"],
    "inproc_no_traces": ["--bus", "inproc", "--no-traces"],
    "ubus": ["--bus", "ubus"],
    "inproc_progress": ["--bus", "inproc", "--progress", "1"],
    # Every kind of held, reordered or replayed frame of the fault seam.
    "inproc_faults": ["--bus", "inproc", "--seed", "3", "--faults",
                      "can.drop=0.01,can.dup=0.01,can.delay=0.02,can.flip=0.005,v2v.reorder=0.1,"
                      "v2v.stale=0.1,v2v.ge=0.05:0.2:1,radar.noise_m=0.2,spat.loss=0.1"],
}


def run_case(name, a, tmp):
    out = os.path.join(tmp, name)
    progress = [] if "--progress" in CASES[name] else ["--progress", "0"]
    cmd = [a.greenwave, "run", "--scenario", a.scenario, "--out", out, "--no-plots"] + progress + CASES[name]
    if "ubus" in CASES[name]:
        cmd += ["--ecu-binary", a.ecu_binary]
    env = dict(os.environ, GREENWAVE_UBUS_DIR=tmp)
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    problems = []
    if p.returncode != 0:
        problems.append(f"greenwave exit {p.returncode}: {p.stderr[-1500:]}")
    try:
        with open(os.path.join(out, "bus_report.json")) as f:
            rp = json.load(f)["run_phase"]
    except (OSError, ValueError, KeyError) as e:
        problems.append(f"bus_report.json has no run_phase: {e}")
        rp = None
    if rp is not None:
        n = rp.get("host_allocations")
        if n is None:
            problems.append("run_phase.host_allocations is null: the heap guard is not linked into greenwave")
        elif rp.get("ticks", 0) <= 0:
            problems.append("the run phase has no ticks")
        elif n != 0:
            problems.append(f"{n} host allocations ({rp.get('host_allocated_bytes')} bytes) in {rp['ticks']} run "
                            f"ticks; the first:\n{rp.get('host_first_allocation')}")
    print(("ok   " if not problems else "FAIL ") + name +
          (f": 0 allocations in {rp['ticks']} run ticks" if not problems else "") +
          "".join("\n     " + x for x in problems))
    return not problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--greenwave", required=True)
    ap.add_argument("--ecu-binary", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="gw_host_heap_") as tmp:
        ok = all([run_case(c, a, tmp) for c in (a.case or list(CASES))])
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
