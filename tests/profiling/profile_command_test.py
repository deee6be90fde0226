#!/usr/bin/python3
"""`greenwave profile RUN_DIR` on a real short bus run (5 greenwave-ecu processes on ubus).

Checks: one table line per ECU and task; every ECU reports 0 heap allocations after init and
a stack high-water mark per task; the exit code agrees with the PASS/FAIL line and with
profile.json; the histogram figure is written; a missing folder and a corrupt statistics file
are refused (exit 2) with a message naming them.
Usage: profile_command_test.py GREENWAVE SHORT_SCENARIO PLOT_SCRIPT
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

TASKS = ("control", "planning", "dp_slice")


def main(gw, scenario, plot):
    tmp = tempfile.mkdtemp(prefix="gw_profile_test_")
    try:
        run = os.path.join(tmp, "run")
        r = subprocess.run([gw, "run", "--scenario", scenario, "--out", run, "--no-plots", "--progress", "0"],
                           capture_output=True, text=True, timeout=240)
        assert r.returncode == 0, f"bus run failed:\n{r.stdout}\n{r.stderr}"
        p = subprocess.run([gw, "profile", run], capture_output=True, text=True)
        print(p.stdout)
        assert p.returncode in (0, 1), p.stderr
        lines = p.stdout.splitlines()
        for k in range(1, 6):
            for t in TASKS:
                assert any(l.split()[:2] == [f"gw{k:02d}", t] for l in lines), f"no line for gw{k:02d} {t}"
        verdict = [l for l in lines if l.startswith("PROFILE ")]
        assert len(verdict) == 1, "one PASS/FAIL line"
        with open(os.path.join(run, "profile.json")) as fh:
            rep = json.load(fh)
        assert rep["pass"] == (p.returncode == 0) == verdict[0].startswith("PROFILE PASS")
        assert rep["pass"] == (len(rep["failures"]) == 0)
        for k in range(1, 6):
            e = rep[f"gw{k:02d}"]
            assert e["heap_allocs_after_init"] == 0, f"gw{k:02d}: heap after init"
            assert e["ram_bytes"] > 0
            for t in TASKS:
                assert e[t]["stack_hwm_bytes"] > 0, f"gw{k:02d} {t}: no stack mark"
            assert e["control"]["p50_us"] <= e["control"]["p99_us"] <= e["control"]["max_us"]
        # The figure.
        png = os.path.join(tmp, "hist.png")
        f = subprocess.run([plot, run, png], capture_output=True, text=True)
        assert f.returncode == 0 and os.path.getsize(png) > 1000, f.stderr
        # Bad input: no folder; a corrupt statistics file.
        bad = subprocess.run([gw, "profile", os.path.join(tmp, "nope")], capture_output=True, text=True)
        assert bad.returncode == 2 and "nope" in bad.stderr, bad.stderr
        with open(os.path.join(run, "ecu", "gw03.json"), "w") as fh:
            fh.write("{ half a file")
        bad = subprocess.run([gw, "profile", run], capture_output=True, text=True)
        assert bad.returncode == 2 and "gw03.json" in bad.stderr, bad.stderr
        print("profile_command_test: ok")
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
