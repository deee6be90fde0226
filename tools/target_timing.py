#!/usr/bin/python3
"""Timing of the ECU image on the target ISA (docs/target.md "Timing"), from QEMU -icount.

Usage: target_timing.py --greenwave build/dev/sim_host/cli/greenwave [--elf-dir DIR]
                        [--solve SCENARIO:VEHICLE ...] [--run RESULTS_DIR ...] [--shift N]

Under `qemu-system-arm -icount shift=N` one guest instruction advances virtual time by 2^N ns,
and the image's SysTick clock runs on virtual time, so every time the image measures is an
instruction count (exact to the SysTick's resolution: one 25 MHz tick, 40 ns = 40 instructions
at N = 0). This prints, for the planner image, one full DP solve and its slices per scenario
(--solve, default paper-I:1 and paper-II:1), and for each platoon run with a target ECU
(--run, a `greenwave run --ecu-target` results folder) the instructions per release of every
task (p50/p99/max over the whole run), each converted to time at the stated core clock and CPI
(sim_host/target/target_report.hpp: 600 MHz, CPI 1) and set against the task table's budget.
Figures are deterministic: the same image and inputs give the same counts on any machine.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

CORE_HZ = 600e6
CPI = 1.0


def us(instr):
    return instr * CPI / CORE_HZ * 1e6


def solve(gw, elf, scenario, vehicle, shift):
    with tempfile.TemporaryDirectory(prefix="gw-target-timing-") as tmp:
        cal = os.path.join(tmp, "v.cal")
        subprocess.run([gw, "target-calibration", "--scenario", scenario, "--vehicle", str(vehicle), "--out", cal],
                       check=True)
        cmd = ["qemu-system-arm", "-M", "mps2-an500", "-cpu", "cortex-m7", "-nographic", "-monitor", "none",
               "-icount", f"shift={shift},align=off,sleep=on", "-semihosting-config", "enable=on,target=native",
               "-kernel", elf, "-device", f"loader,file={cal},addr=0x00200000,force-raw=on",
               "-serial", "null", "-serial", "stdio"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    if p.returncode != 0:
        sys.exit(f"target_timing: the planner image failed on {scenario} vehicle {vehicle}: {p.stdout}{p.stderr}")
    f = {}
    for line in p.stdout.splitlines():
        m = re.match(r"plan (solve_ns|slice_ns) (.*)", line)
        if m:
            w = m.group(2).split()
            if m.group(1) == "solve_ns":
                f["solve"] = int(w[0]) >> shift
                f["slices"] = int(w[2])
                f["units"] = int(w[4])
            else:
                kv = dict(zip(w[0::2], w[1::2]))
                f.update({f"slice_{k}": int(v) >> shift for k, v in kv.items()})
    return f


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--greenwave", required=True)
    ap.add_argument("--elf-dir", default="build/cortex-m7/hal/board/mps2_an500")
    ap.add_argument("--solve", nargs="*", default=["paper-I:1", "paper-II:1"])
    ap.add_argument("--run", nargs="*", default=[])
    ap.add_argument("--shift", type=int, default=0)
    a = ap.parse_args()
    elf = os.path.join(a.elf_dir, "greenwave-plan-m7.elf")
    if not os.path.isfile(elf):
        sys.exit(f"target_timing: {elf} not built (cmake --preset cortex-m7 && cmake --build --preset cortex-m7)")
    print(f"Target: QEMU mps2-an500 (Cortex-M7), -icount shift={a.shift}; time at {CORE_HZ / 1e6:.0f} MHz, CPI {CPI}")
    print()
    print("| one full DP solve (planner image) | instructions | slices (units each) | at the stated clock | "
          "slice p50 / p99 / max [instructions] | slice max at the stated clock |")
    print("|---|---|---|---|---|---|")
    for item in a.solve:
        sc, v = item.rsplit(":", 1)
        f = solve(a.greenwave, elf, sc, int(v), a.shift)
        print(f"| {sc} vehicle {v} | {f['solve']:,} | {f['slices']} ({f['units']}) | {us(f['solve']) / 1e3:.1f} ms | "
              f"{f['slice_p50']:,} / {f['slice_p99']:,} / {f['slice_max']:,} | {us(f['slice_max']):.0f} µs |")
    for run in a.run:
        for name in sorted(os.listdir(os.path.join(run, "ecu"))):
            if not name.endswith(".json"):
                continue
            with open(os.path.join(run, "ecu", name)) as fh:
                rep = json.load(fh)
            if "target" not in rep:
                continue
            print()
            print(f"{run}: {name[:-5]} on the target, {rep['counters'].get('run_ticks', 0)} run ticks")
            print()
            print("| task | releases | instructions p50 / p99 / max | max at the stated clock | budget | stack high-water / size |")
            print("|---|---|---|---|---|---|")
            for task, v in rep["target"]["instructions_per_release"].items():
                t = rep["tasks"][task]
                verdict = "fits" if us(v["max"]) <= v["budget_us"] else "OVER"
                print(f"| {task} | {t['count']:,} | {v['p50']:,.0f} / {v['p99']:,.0f} / {v['max']:,.0f} | "
                      f"{us(v['max']):.1f} µs | {v['budget_us']} µs ({verdict}) | "
                      f"{t['stack_hwm_bytes']:,} / {t['stack_budget_bytes']:,} B |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
