#!/usr/bin/python3
"""tools/campaign end to end on the short scenario (10 runs): the local engine and a real Dask
cluster (`dask scheduler` + two `dask worker` on 127.0.0.1) give identical rows; --resume runs
only what is missing; an interrupt keeps every finished row; a hung run is recorded as a
timeout and a crashed one as a crash, and the campaign goes on."""

import argparse
import csv
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

SRC = os.environ.get("GREENWAVE_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CAMPAIGN = os.path.join(SRC, "tools", "campaign", "campaign.py")
SHORT = os.path.join(SRC, "tests", "bus_run", "short.toml")
GREENWAVE = None

SPEC = """[campaign]
scenario = "{scenario}"
runs = {runs}
seed = 7
transport = "inproc"
timeout_s = {timeout}

[faults]
"v2v.loss" = {{ uniform = [0.0, 0.5] }}
"v2v.latency_ms" = {{ grid = [0.0, 250.0, 500.0] }}
"can.flip" = {{ uniform = [0.0, 0.01] }}
"spat.outage" = {{ window = {{ start = [0.0, 100.0], length = [0.0, 30.0] }}, probability = 0.5 }}
"ecu.restart" = {{ restart = {{ nodes = [1, 5], t = [10.0, 100.0] }}, probability = 0.5 }}

[report]
axes = ["v2v.loss", "v2v.latency_ms"]
"""


def rows(d):
    with open(os.path.join(d, "campaign.csv"), newline="") as f:
        return list(csv.DictReader(f))


def read(path):
    with open(path) as f:
        return f.read()


def comparable(rs):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rs]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


class Campaign(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gw_campaign_test_")
        cls.spec = cls.write_spec("spec.toml", 10, 300)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def write_spec(cls, name, runs, timeout):
        p = os.path.join(cls.tmp, name)
        with open(p, "w") as f:
            f.write(SPEC.format(scenario=SHORT, runs=runs, timeout=timeout))
        return p

    def campaign(self, out, *extra, spec=None, greenwave=None, check=True):
        cmd = ["/usr/bin/python3", CAMPAIGN, spec or self.spec, "--out", os.path.join(self.tmp, out),
               "--greenwave", greenwave or GREENWAVE] + list(extra)
        p = subprocess.run(cmd, capture_output=True, text=True)
        if check:
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return p

    def local(self):
        if not hasattr(Campaign, "_local"):
            self.campaign("local", "--workers", "2")
            Campaign._local = rows(os.path.join(self.tmp, "local"))
        return Campaign._local

    def test_local_rows_report_and_figures(self):
        rs = self.local()
        self.assertEqual([int(r["run"]) for r in rs], list(range(10)))
        self.assertTrue(all(r["status"] == "ok" for r in rs), rs)
        # The grid axis cycles; the drawn faults are in the row and in its replay command.
        self.assertEqual([r["fault:v2v.latency_ms"] for r in rs[:3]], ["0.0", "250.0", "500.0"])
        for r in rs:
            self.assertIn(f"--seed {r['seed']}", r["replay"])
            if r["faults"]:
                self.assertIn(r["faults"], r["replay"])
            self.assertGreaterEqual(int(r["e2e_rejected_by_ecus"]), int(r["frames_corrupted_to_ecus"]))
            self.assertGreaterEqual(int(r["e2e_rejected_by_host"]), int(r["frames_corrupted_to_host"]))
        self.assertTrue(any(int(r["ecu_restarts"]) for r in rs))
        d = os.path.join(self.tmp, "local")
        rep = read(os.path.join(d, "report.md"))
        self.assertIn("| runs | 10 (10 ok) |", rep)
        self.assertIn("## Worst runs", rep)
        for fig in ("fig_min_gap_vs_v2v.png", "fig_safe_map.png"):
            self.assertGreater(os.path.getsize(os.path.join(d, fig)), 10000)

    def test_dask_cluster_gives_the_local_rows(self):
        port = free_port()
        addr = f"127.0.0.1:{port}"
        logs = [open(os.path.join(self.tmp, n), "w") for n in ("scheduler.log", "worker1.log", "worker2.log")]
        procs = [subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                   "--dashboard-address", "127.0.0.1:0"], stdout=logs[0], stderr=subprocess.STDOUT,
                                  start_new_session=True)]
        try:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                try:
                    socket.create_connection(("127.0.0.1", port), timeout=1).close()
                    break
                except OSError:
                    time.sleep(0.3)
            for lg in logs[1:]:
                procs.append(subprocess.Popen(["dask", "worker", f"tcp://{addr}", "--nthreads", "1",
                                               "--dashboard-address", "127.0.0.1:0"], stdout=lg,
                                              stderr=subprocess.STDOUT, start_new_session=True))
            self.campaign("dask", "--engine", f"dask://{addr}")
            self.assertEqual(comparable(rows(os.path.join(self.tmp, "dask"))), comparable(self.local()))
            # Both workers took runs.
            wl = [read(os.path.join(self.tmp, n)) for n in ("worker1.log", "worker2.log")]
            self.assertTrue(all("Registered to" in w for w in wl), wl)
        finally:
            for p in reversed(procs):
                os.killpg(p.pid, signal.SIGTERM)
            for p in procs:
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
            for lg in logs:
                lg.close()

    def test_resume_runs_only_the_missing_rows(self):
        src = os.path.join(self.tmp, "local")
        self.local()
        d = os.path.join(self.tmp, "resume")
        shutil.copytree(src, d)
        kept = rows(d)[:6]
        with open(os.path.join(d, "campaign.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(kept[0].keys()))
            w.writeheader()
            w.writerows(kept)
        stamp = {r["run"]: os.path.getmtime(os.path.join(d, "runs", f"{int(r['run']):04d}", "run.log")) for r in kept}
        p = self.campaign("resume", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("pass --resume", p.stderr)
        self.campaign("resume", "--resume", "--workers", "2")
        self.assertEqual(comparable(rows(d)), comparable(self.local()))
        for run, t in stamp.items():
            self.assertEqual(os.path.getmtime(os.path.join(d, "runs", f"{int(run):04d}", "run.log")), t, run)

    def test_interrupt_keeps_every_finished_row(self):
        out = os.path.join(self.tmp, "interrupted")
        p = subprocess.Popen(["/usr/bin/python3", CAMPAIGN, self.spec, "--out", out, "--greenwave", GREENWAVE,
                              "--workers", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline:
            if os.path.exists(os.path.join(out, "campaign.csv")) and len(rows(out)) >= 2:
                break
            time.sleep(0.2)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 130, err)
        got = rows(out)
        self.assertGreaterEqual(len(got), 2)
        self.assertLess(len(got), 10)
        want = {r["run"]: r for r in comparable(self.local())}
        for r in comparable(got):
            self.assertEqual(r, want[r["run"]])
        self.assertIn("(interrupted)", read(os.path.join(out, "report.md")))

    def test_hung_and_crashed_runs_are_recorded_and_the_campaign_goes_on(self):
        wrapper = os.path.join(self.tmp, "greenwave_wrapper.sh")
        with open(wrapper, "w") as f:
            # Runs with an ECU restart crash; runs with a SPaT outage hang.
            f.write("#!/bin/sh\ncase \"$*\" in\n  *ecu.restart*) kill -SEGV $$ ;;\n  *spat.outage*) sleep 120 ;;\n"
                    f"esac\nexec {GREENWAVE} \"$@\"\n")
        os.chmod(wrapper, 0o755)
        spec = self.write_spec("timeout.toml", 10, 30)
        self.campaign("faulty", spec=spec, greenwave=wrapper)
        rs = rows(os.path.join(self.tmp, "faulty"))
        self.assertEqual(len(rs), 10)
        for r in rs:
            want = "crash" if "ecu.restart" in r["faults"] else ("timeout" if "spat.outage" in r["faults"] else "ok")
            self.assertEqual(r["status"], want, r)
        self.assertTrue(any(r["status"] == "crash" for r in rs) and any(r["status"] == "timeout" for r in rs))

    def test_bad_spec_is_refused_with_where_and_what(self):
        bad = os.path.join(self.tmp, "bad.toml")
        with open(bad, "w") as f:
            f.write('[campaign]\nscenario = "paper-II"\nruns = 3\nseed = 1\n[faults]\n"v2v.loss" = { uniform = [0.5, 0.1] }\n')
        p = self.campaign("bad", spec=bad, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("'v2v.loss': uniform = [min, max] with min <= max", p.stderr)
        p = self.campaign("bad2", "--engine", "dask://h:1", "--workers", "2", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--workers applies to the local engine", p.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--greenwave", required=True)
    a, rest = ap.parse_known_args()
    GREENWAVE = os.path.abspath(a.greenwave)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
