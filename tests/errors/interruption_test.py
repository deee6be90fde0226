#!/usr/bin/python3
"""Nothing lost: a `greenwave run` on ubus (host + one greenwave-ecu process per vehicle)
stopped by SIGINT, by SIGTERM, by the crash of one ECU (SIGKILL) or by a full disk keeps
every trace frame written so far and a valid summary.json marked "complete": false, in
OUT.incomplete (the run wrote beside OUT; OUT itself is never touched by a failed run:
results_folder_test.py).

Per case: exit code 1; OUT.incomplete/summary.json parses as JSON with complete == false and
a reason; every can/gwNN.log parses to its last line with greenwave-trace stats (exit 0,
nothing malformed) and ends with a newline; the run's ubus channel files are gone; no
heap_guard backtrace on stderr (a stop request ends the run phase; the host reports its
run-phase allocations in bus_report.json, not on stderr).
Usage: interruption_test.py --bin-dir <build dir> [--case NAME]
"""

import argparse
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(SRC, "tests", "bus_run", "short.toml")


def start(gw, out, ubus, err_path, extra=()):
    env = dict(os.environ, GREENWAVE_UBUS_DIR=ubus)
    err = open(err_path, "w")
    p = subprocess.Popen([gw, "run", "--scenario", SCENARIO, "--out", out, "--bus", "ubus", "--progress", "1",
                          "--no-plots", *extra], stdout=subprocess.DEVNULL, stderr=err, env=env)
    return p


def wait_for_run_phase(p, err_path, timeout=240):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if p.poll() is not None:
            return False
        text = open(err_path, errors="replace").read()
        # "t = 2.3 s" on the progress line: released, vehicles moving, frames on every channel
        if "t = " in text and any(float(x.split()[0]) >= 2.0 for x in text.split("t = ")[1:] if x[:1].isdigit()):
            return True
        time.sleep(0.05)
    return False


def ecu_children(pid):
    kids = []
    for d in glob.glob("/proc/[0-9]*"):
        try:
            stat = open(d + "/stat").read()
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                kids.append(int(os.path.basename(d)))
        except (OSError, ValueError, IndexError):
            pass
    return kids


def check_results(trace_tool, out, ubus, problems, expect_traces=True):
    try:
        with open(os.path.join(out, "summary.json")) as f:
            j = json.load(f)
        if j.get("complete") is not False:
            problems.append(f"summary.json complete = {j.get('complete')!r}, expected false")
        if not j.get("incomplete_reason"):
            problems.append("summary.json has no incomplete_reason")
    except (OSError, ValueError) as e:
        problems.append(f"summary.json is not valid JSON: {e}")
    logs = sorted(glob.glob(os.path.join(out, "can", "gw*.log")))
    if expect_traces and not logs:
        problems.append("no candump traces")
    frames = 0
    for log in logs:
        data = open(log, "rb").read()
        if data and not data.endswith(b"\n"):
            problems.append(f"{log}: last line is cut")
        r = subprocess.run([trace_tool, "stats", log], capture_output=True, text=True)
        # An empty log (the disk was full before its first frame) is whole; stats says
        # "no frames" with exit 1 for it.
        empty_ok = not data and r.returncode == 1 and "no frames" in r.stderr
        if r.returncode != 0 and not empty_ok:
            problems.append(f"{log}: greenwave-trace stats exit {r.returncode}: {r.stderr.strip()[:300]}")
        frames += data.count(b"\n")
    left = glob.glob(os.path.join(ubus, "greenwave-ubus-*"))
    if left:
        problems.append(f"ubus files left behind: {left}")
    return frames


def run_case(name, bins, tmp):
    gw, trace_tool = bins
    out = os.path.join(tmp, name)
    err_path = os.path.join(tmp, name + ".stderr")
    ubus = os.path.join(tmp, name + "-ubus")
    os.makedirs(ubus)
    problems = []
    mounted = False
    if name == "disk_full":
        # The run writes beside --out: the small file system holds both.
        fs = os.path.join(tmp, name + "-fs")
        os.makedirs(fs)
        out = os.path.join(fs, "o")
        mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", fs],
                                 capture_output=True).returncode == 0
        if not mounted:
            print(f"FAIL {name}: cannot mount a small tmpfs here (needs root / CAP_SYS_ADMIN)")
            return False
    try:
        p = start(gw, out, ubus, err_path)
        if name in ("sigint", "sigterm", "ecu_crash"):
            if not wait_for_run_phase(p, err_path):
                p.kill()
                print(f"FAIL {name}: the run phase never started:\n" + open(err_path).read()[-2000:])
                return False
            if name == "ecu_crash":
                kids = ecu_children(p.pid)
                if not kids:
                    problems.append("no ECU child process found")
                else:
                    os.kill(sorted(kids)[2 % len(kids)], signal.SIGKILL)
            else:
                p.send_signal(signal.SIGINT if name == "sigint" else signal.SIGTERM)
        rc = p.wait(timeout=300)
        if rc != 1:
            problems.append(f"exit {rc}, expected 1")
        err = open(err_path, errors="replace").read()
        want = {"sigint": "interrupted", "sigterm": "interrupted", "ecu_crash": "ECU node",
                "disk_full": "No space left on device"}[name]
        if want not in err:
            problems.append(f"stderr lacks '{want}': {err[-600:]}")
        if "heap_guard" in err:
            problems.append("stderr has a heap_guard report: " + err[err.index("heap_guard"):][:300])
        if out + ".incomplete" not in err:
            problems.append(f"stderr does not name {out}.incomplete: {err[-600:]}")
        frames = check_results(trace_tool, out + ".incomplete", ubus, problems, expect_traces=name != "disk_full")
    finally:
        if mounted:
            subprocess.run(["umount", os.path.dirname(out)])
    ok = not problems
    print(("ok   " if ok else "FAIL ") + f"{name}: {frames} frames kept" + "".join("\n     " + x for x in problems))
    return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--case", action="append")
    a = ap.parse_args()
    bins = (os.path.join(a.bin_dir, "sim_host/cli/greenwave"), os.path.join(a.bin_dir, "tools/trace/greenwave-trace"))
    cases = a.case or ["sigint", "sigterm", "ecu_crash", "disk_full"]
    with tempfile.TemporaryDirectory(prefix="gw_interrupt_") as tmp:
        results = [run_case(c, bins, tmp) for c in cases]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
