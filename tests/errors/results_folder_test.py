#!/usr/bin/python3
"""Nothing lost, nothing stale: `greenwave run` replaces its --out whole or not at all.

Each case starts from an earlier result at OUT and hashes every file of it first:
  refused  --bus ubus:NAME while a live run holds NAME (its lock taken here): exit 2; OUT
           byte-identical; nothing is left beside it
  failed   --ecu-binary /bin/false (every ECU exits before joining): exit 1; OUT byte-identical;
           the run's own output in OUT.incomplete, which the message names
  sigterm  SIGTERM mid-run (ubus, one greenwave-ecu process per vehicle): exit 1; OUT
           byte-identical; the results so far in OUT.incomplete ("complete": false), named in
           the message; no heap_guard report (shutdown is not the run phase)
  stale    a 5-vehicle bus run into a 20-vehicle folder: exit 0; OUT holds the new run's files
           and nothing else (no vehicle_06..20.csv, no can/gw06..20.log)
Usage: results_folder_test.py --bin-dir <build dir> [--case NAME]
"""

import argparse
import fcntl
import glob
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHORT = os.path.join(SRC, "tests", "bus_run", "short.toml")


def hashes(folder):
    out = {}
    for dirpath, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(dirpath, f)
            out[os.path.relpath(p, folder)] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out


def beside(out):
    """Entries next to OUT that belong to it (OUT.partial-*, OUT.incomplete, OUT.previous-*)."""
    return sorted(os.path.basename(p) for p in glob.glob(out + ".*"))


def run(gw, args, env, **kw):
    return subprocess.run([gw, "run", *args], env=env, capture_output=True, text=True, errors="replace", **kw)


def earlier_result(gw, out, env, problems, args=None):
    r = run(gw, args or ["--scenario", SHORT, "--out", out, "--bus", "direct", "--no-plots"], env)
    if r.returncode != 0:
        problems.append(f"the earlier run failed: {r.stderr[-500:]}")
    return hashes(out)


def same(before, out, problems):
    after = hashes(out)
    if after != before:
        changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
        problems.append(f"{out} changed: {changed[:8]}{' …' if len(changed) > 8 else ''}")


def check_incomplete(out, stderr, problems):
    kept = out + ".incomplete"
    if kept not in stderr:
        problems.append(f"the message does not name {kept}: {stderr[-400:]}")
    try:
        j = json.load(open(os.path.join(kept, "summary.json")))
        if j.get("complete") is not False:
            problems.append(f"{kept}/summary.json complete = {j.get('complete')!r}, expected false")
    except (OSError, ValueError) as e:
        problems.append(f"{kept}/summary.json: {e}")


def wait_for_run_phase(p, err_path, timeout=240):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if p.poll() is not None:
            return False
        text = open(err_path, errors="replace").read()
        if "t = " in text and any(float(x.split()[0]) >= 2.0 for x in text.split("t = ")[1:] if x[:1].isdigit()):
            return True
        time.sleep(0.05)
    return False


def case_refused(gw, tmp, env, problems):
    out = os.path.join(tmp, "o")
    before = earlier_result(gw, out, env, problems)
    lock = open(os.path.join(env["GREENWAVE_UBUS_DIR"], "greenwave-ubus-duplock"), "w")
    fcntl.flock(lock, fcntl.LOCK_EX)
    try:
        r = run(gw, ["--scenario", SHORT, "--out", out, "--bus", "ubus:dup", "--no-plots"], env)
    finally:
        lock.close()
    if r.returncode != 2 or "is in use by a live run" not in r.stderr:
        problems.append(f"exit {r.returncode}, expected 2 'in use by a live run': {r.stderr[-400:]}")
    same(before, out, problems)
    if beside(out):
        problems.append(f"left beside {out}: {beside(out)}")


def case_failed(gw, tmp, env, problems):
    out = os.path.join(tmp, "o")
    before = earlier_result(gw, out, env, problems)
    r = run(gw, ["--scenario", SHORT, "--out", out, "--bus", "ubus", "--ecu-binary", "/bin/false", "--no-plots"], env)
    if r.returncode != 1:
        problems.append(f"exit {r.returncode}, expected 1: {r.stderr[-400:]}")
    same(before, out, problems)
    check_incomplete(out, r.stderr, problems)
    if beside(out) != ["o.incomplete"]:
        problems.append(f"beside {out}: {beside(out)}, expected only o.incomplete")


def case_sigterm(gw, tmp, env, problems):
    out = os.path.join(tmp, "o")
    before = earlier_result(gw, out, env, problems)
    err_path = os.path.join(tmp, "stderr")
    with open(err_path, "w") as err:
        p = subprocess.Popen([gw, "run", "--scenario", SHORT, "--out", out, "--bus", "ubus", "--progress", "1",
                              "--no-plots"], stdout=subprocess.DEVNULL, stderr=err, env=env)
        if not wait_for_run_phase(p, err_path):
            p.kill()
            problems.append("the run phase never started: " + open(err_path).read()[-1000:])
            return
        same(before, out, problems)  # mid-run, too
        p.send_signal(signal.SIGTERM)
        rc = p.wait(timeout=300)
    stderr = open(err_path, errors="replace").read()
    if rc != 1 or "interrupted" not in stderr:
        problems.append(f"exit {rc}, expected 1 'interrupted': {stderr[-400:]}")
    if "heap_guard" in stderr:
        problems.append("stderr has a heap_guard report: " + stderr[stderr.index("heap_guard"):][:300])
    same(before, out, problems)
    check_incomplete(out, stderr, problems)
    if not glob.glob(os.path.join(out + ".incomplete", "can", "gw*.log")):
        problems.append("no candump traces in the incomplete result")


def case_stale(gw, tmp, env, problems):
    out = os.path.join(tmp, "o")
    # A 20-vehicle result (the paper's platoon without the planner) with the candump logs a
    # 20-vehicle bus run leaves.
    earlier_result(gw, out, env, problems, ["--scenario", "paper-I", "--controller", "baseline", "--out", out, "--no-plots"])
    os.makedirs(os.path.join(out, "can"), exist_ok=True)
    for k in range(1, 21):
        open(os.path.join(out, "can", f"gw{k:02}.log"), "w").write("(0.000000) gw 123#00\n")
    r = run(gw, ["--scenario", SHORT, "--out", out, "--bus", "inproc", "--no-plots", "--progress", "0"], env)
    if r.returncode != 0:
        problems.append(f"exit {r.returncode}: {r.stderr[-400:]}")
    csvs = sorted(os.listdir(os.path.join(out, "timeseries")))
    logs = sorted(f for f in os.listdir(os.path.join(out, "can")) if f.endswith(".log"))
    if csvs != [f"vehicle_{k:02}.csv" for k in range(1, 6)]:
        problems.append(f"timeseries/: {csvs}")
    if logs != [f"gw{k:02}.log" for k in range(1, 6)]:
        problems.append(f"can/: {logs}")
    if beside(out):
        problems.append(f"left beside {out}: {beside(out)}")


CASES = {"refused": case_refused, "failed": case_failed, "sigterm": case_sigterm, "stale": case_stale}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    a = ap.parse_args()
    gw = os.path.join(a.bin_dir, "sim_host/cli/greenwave")
    ok = True
    for name in a.case or sorted(CASES):
        tmp = tempfile.mkdtemp(prefix=f"gw_results_{name}_")
        try:
            ubus = os.path.join(tmp, "ubus")
            os.makedirs(ubus)
            env = dict(os.environ, GREENWAVE_UBUS_DIR=ubus)
            problems = []
            CASES[name](gw, tmp, env, problems)
            print(("ok   " if not problems else "FAIL ") + name + "".join("\n     " + p for p in problems))
            ok = ok and not problems
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
