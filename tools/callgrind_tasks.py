#!/usr/bin/python3
"""Instructions per task release, counted by valgrind's callgrind (machine-load independent).

Runs the fixed workloads of gw_instr_workload (tests/profiling/instr_workload.cpp) under
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect=<task function>
so that only the task's own code (inclusive of its callees) is counted; the workload dumps the
counters after every measured release (CALLGRIND_DUMP_STATS), so each dump file's "totals:"
is one release. Reports min / mean / worst per release for
  control  (leader tracking its DP reference, CACC follower, ACC fallback),
  planning (EcuStatus and SPaT check), dp_slice (the DP slices of one release while planning),
and the instructions of one full DP solve. Writes them as JSON (--out), which
`greenwave profile RUN_DIR` shows when it is RUN_DIR/instructions.json.

--repeat-check runs the dp_solve workload and the CACC control law (EcuApp::control_step of the
cacc workload) twice and fails (exit 1) unless the counts are equal: the figures do not depend
on the machine or its load. (The whole control task also holds its own time measurement —
clock reads, the histogram update — whose path varies by a few tens of instructions with the
values measured; its per-release figures are reported, not compared.)

Usage: callgrind_tasks.py --workload build/release/tests/profiling/gw_instr_workload
                          [--releases N] [--out FILE.json] [--repeat-check] [--source DIR]
                          [--solve-scenario paper-II]
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

# (phase, task of the table, function whose inclusive cost is collected)
PHASES = [
    ("leader", "control", "gw::fw::EcuNode::control_task*"),
    ("cacc", "control", "gw::fw::EcuNode::control_task*"),
    ("acc", "control", "gw::fw::EcuNode::control_task*"),
    ("planning", "planning", "gw::fw::EcuNode::planning_task*"),
    ("dp_slice", "dp_slice", "gw::fw::EcuNode::dp_slices*"),
]
DP_SOLVE = ("dp_solve", "dp_solve", "gw::fw::EcuApp::plan_step*")


def run_phase(workload, phase, function, releases, env, extra=()):
    """Returns the instructions of each measured release (one per dump)."""
    with tempfile.TemporaryDirectory(prefix="gw_callgrind_") as tmp:
        out = os.path.join(tmp, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no", f"--toggle-collect={function}",
               f"--callgrind-out-file={out}", workload, phase, str(releases), *extra]
        p = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{phase}: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout}{p.stderr[-2000:]}")
        counts = []
        for f in sorted(glob.glob(out + ".*"), key=lambda s: int(s.rsplit(".", 1)[1])):
            trigger, total = "", None
            with open(f) as fh:
                for line in fh:
                    if line.startswith("desc: Trigger:"):
                        trigger = line
                    elif line.startswith("totals:"):
                        total = int(line.split()[1])
            if "Client Request" in trigger and total is not None:
                counts.append(total)
        if not counts:
            raise RuntimeError(f"{phase}: no per-release dumps (valgrind output:\n{p.stderr[-2000:]})")
        if max(counts) == 0:
            raise RuntimeError(f"{phase}: 0 instructions in {function} (inlined? the symbol must exist)")
        return counts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workload", required=True)
    ap.add_argument("--releases", type=int, default=300)
    ap.add_argument("--out")
    ap.add_argument("--repeat-check", action="store_true")
    ap.add_argument("--solve-scenario", default="paper-II", help="scenario of the second full DP solve")
    ap.add_argument("--source", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    a = ap.parse_args()
    if shutil.which("valgrind") is None:
        print("callgrind_tasks: valgrind not found (tools/bootstrap installs it)", file=sys.stderr)
        return 2
    if not os.access(a.workload, os.X_OK):
        print(f"callgrind_tasks: --workload {a.workload}: not an executable", file=sys.stderr)
        return 2
    if a.releases < 1:
        print("callgrind_tasks: --releases must be ≥ 1", file=sys.stderr)
        return 2
    env = dict(os.environ, GREENWAVE_SOURCE_DIR=os.path.abspath(a.source))
    try:
        if a.repeat_check:
            ok = True
            for phase, _, fn in (DP_SOLVE, ("cacc", "control", "gw::fw::EcuApp::control_step*")):
                n = 1 if phase == "dp_solve" else min(a.releases, 50)
                r1 = run_phase(a.workload, phase, fn, n, env)
                r2 = run_phase(a.workload, phase, fn, n, env)
                same = r1 == r2
                ok = ok and same
                print(f"{phase}: run 1 {sum(r1)} instructions, run 2 {sum(r2)} -> {'equal' if same else 'DIFFERENT'}")
            return 0 if ok else 1
        result = {}
        print(f"{'phase':<10} {'task':<9} {'releases':>8} {'min':>10} {'mean':>10} {'worst':>10}  instructions per release")
        for phase, task, fn in PHASES:
            c = run_phase(a.workload, phase, fn, a.releases, env)
            mean = sum(c) / len(c)
            print(f"{phase:<10} {task:<9} {len(c):>8} {min(c):>10} {mean:>10.0f} {max(c):>10}")
            t = result.setdefault(task, {"worst_per_release": 0, "phases": {}})
            t["phases"][phase] = {"releases": len(c), "min": min(c), "mean": mean, "worst": max(c)}
            t["worst_per_release"] = max(t["worst_per_release"], max(c))
        result["dp_solve"] = {}
        for scen in ("short_route", a.solve_scenario):
            extra = () if scen == "short_route" else (scen,)
            solve = run_phase(a.workload, DP_SOLVE[0], DP_SOLVE[2], 1, env, extra)
            result["dp_solve"][scen] = solve[0]
            print(f"dp_solve ({scen}, vehicle 1): one full DP solve {solve[0]} instructions")
        if a.out:
            with open(a.out, "w") as fh:
                json.dump(result, fh, indent=2)
            print(f"wrote {a.out}")
        return 0
    except RuntimeError as e:
        print(f"callgrind_tasks: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
