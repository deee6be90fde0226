#!/usr/bin/python3
"""A platoon run whose vehicle K is the target ECU (docs/target.md): the Cortex-M7 image under
QEMU's mps2-an500, on SLCAN, beside greenwave-ecu processes on ubus, in lockstep, against the
same scenario with every ECU a host process. Passes when the target run has the same leaders
(role and reason per vehicle), 0 stops, 0 red crossings and 0 collisions, every vehicle
finished, and every vehicle's energy and travel time within 0.01 % of the all-host run; and
when the target's report (ecu/gwKK.json) names its instruction counts.

Usage: target_platoon_test.py GREENWAVE SCENARIO.toml K
"""
import json
import os
import subprocess
import sys
import tempfile

REL_TOL = 1e-4  # 0.01 %


def run(gw, scenario, out, extra):
    cmd = [gw, "run", "--scenario", scenario, "--out", out, "--no-plots", "--deterministic"] + extra
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1500)
    if p.returncode != 0:
        print(p.stdout[-3000:], p.stderr[-3000:])
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    gw, scenario, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with tempfile.TemporaryDirectory(prefix="gw-target-platoon-") as tmp:
        host = run(gw, scenario, os.path.join(tmp, "host"), [])
        tgt_dir = os.path.join(tmp, "target")
        # The target runs under instruction-counting emulation, slower than a process: a
        # generous lockstep wait, so a loaded machine cannot fail the test.
        target = run(gw, scenario, tgt_dir, ["--ecu-target", f"qemu:{k}", "--tick-timeout-s", "120"])
        bad = []
        if not target.get("complete"):
            bad.append("the target run is not complete")
        for h, t in zip(host["vehicles"], target["vehicles"]):
            i = h["index"]
            if (h["role"], h["reason"]) != (t["role"], t["reason"]):
                bad.append(f"vehicle {i}: role {t['role']}/{t['reason']} on the target run, {h['role']}/{h['reason']} all-host")
            for key in ("stops", "red_crossings", "collisions"):
                if t[key] != 0:
                    bad.append(f"vehicle {i}: {key} {t[key]}")
            if not t.get("finished", True):
                bad.append(f"vehicle {i}: did not finish")
            for key in ("energy_wh", "travel_time_s"):
                rel = abs(t[key] - h[key]) / max(abs(h[key]), 1e-12)
                print(f"vehicle {i} {key}: all-host {h[key]:.6f} target run {t[key]:.6f} (rel {rel:.2e})")
                if rel > REL_TOL:
                    bad.append(f"vehicle {i}: {key} {t[key]} differs from {h[key]} by {rel:.2e} (> {REL_TOL})")
        report_path = os.path.join(tgt_dir, "ecu", f"gw{k:02d}.json")
        try:
            with open(report_path) as f:
                rep = json.load(f)
            instr = rep["target"]["instructions_per_release"]
            for task in ("control", "planning", "dp_slice"):
                v = instr[task]
                print(f"target {task}: instructions p50 {v['p50']:.0f} p99 {v['p99']:.0f} max {v['max']:.0f} "
                      f"({v['max_us_at_target_clock']:.1f} us at the stated clock, budget {v['budget_us']} us)")
            if rep["tasks"]["control"]["count"] == 0:
                bad.append("the target ran no control release")
        except (OSError, KeyError, ValueError) as e:
            bad.append(f"{report_path}: no target report ({e})")
        if bad:
            print("FAIL:\n  " + "\n  ".join(bad))
            return 1
        print(f"PASS: vehicle {k} on the target, {len(host['vehicles'])} vehicles as all-host within {REL_TOL:.0e}")
        return 0


if __name__ == "__main__":
    sys.exit(main())
