#!/usr/bin/python3
"""SecOC attack test: a greenwave run (ECU processes + host on ubus or real SocketCAN, lockstep)
with an attacker process (greenwave-attack) on the same channels, then the checks of docs/secoc.md:
no red crossing, no collision, no ECU acted on the forged input (no SPaT change applied; the
SPaT of the scenario is the calibrated one), and the ECU counters name the attack.

  attack_test.py --greenwave G --attacker A --scenario S --attack NAME [--expect-unprotected]
                 [--bus ubus | socketcan:PREFIX] [--run-timeout-s T] [-- attacker args]

--bus socketcan:PREFIX: the run's channels are the interfaces PREFIX1 … PREFIXn (they must
exist, e.g. vcan1 … vcan5 in the VM, tests/vm/secoc_attack_vcan.sh); the attacker opens the
same interfaces. Default ubus (channels in a private GREENWAVE_UBUS_DIR).

--expect-unprotected: the scenario has no [secoc]; the test then asserts the attack WORKS
(some ECU applied the forged SPaT), which shows the checks can fail.
Exit 0 on pass, 1 on a failed check (each printed), 2 on a setup error."""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--greenwave", required=True)
    ap.add_argument("--attacker", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--attack", required=True)
    ap.add_argument("--vehicles", type=int, default=5)
    ap.add_argument("--channels", default="", help="1-based channels to attack, comma separated (default all)")
    ap.add_argument("--expect-unprotected", action="store_true")
    ap.add_argument("--join-after-s", type=float, default=0.5, help="attacker joins this long after every ECU joined")
    ap.add_argument("--bus", default="ubus", help="ubus (default) or socketcan:PREFIX")
    ap.add_argument("--run-timeout-s", type=float, default=500.0, help="the greenwave run must end within this")
    ap.add_argument("rest", nargs="*")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="gw-secoc-")
    env = dict(os.environ, GREENWAVE_UBUS_DIR=os.path.join(tmp, "ubus"))
    os.makedirs(env["GREENWAVE_UBUS_DIR"])
    if a.bus == "ubus":
        run_bus, chan_uri = "ubus:atk", lambda k: f"ubus:atk{k:02}"
    elif a.bus.startswith("socketcan:") and len(a.bus) > len("socketcan:"):
        run_bus, chan_uri = a.bus, lambda k: f"{a.bus}{k}"
    else:
        print(f"attack_test: --bus {a.bus}: expected ubus or socketcan:PREFIX")
        return 2
    out = os.path.join(tmp, "run")
    run = subprocess.Popen([a.greenwave, "run", "--scenario", a.scenario, "--bus", run_bus, "--out", out,
                            "--no-plots", "--progress", "0"], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    chans = [int(c) for c in a.channels.split(",")] if a.channels else range(1, a.vehicles + 1)
    # The attacker joins the running bus: one that joined before the ECUs would be counted as a
    # node by the host's wait for its ECUs (ubus counts a channel's nodes), and the ECU joining
    # after it would miss the first SimSync. So: channels there, ECUs joined, then the attacker.
    # An ECU prints its first line after it opened its port (ecu/gwNN.out, in the folder the
    # run writes beside --out until it finishes).
    def joined(k):
        try:
            return "greenwave-ecu node" in open(os.path.join(f"{out}.partial-{run.pid}", "ecu", f"gw{k:02}.out")).read()
        except OSError:
            return False
    deadline = time.time() + 120
    while time.time() < deadline and not all(joined(k) for k in range(1, a.vehicles + 1)):
        time.sleep(0.05)
    time.sleep(a.join_after_s)
    cmd = [a.attacker, "--attack", a.attack, "--wait-s", "60"]
    for k in chans:
        cmd += ["--bus", chan_uri(k)]
    atk = subprocess.Popen(cmd + a.rest, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        run_out, _ = run.communicate(timeout=a.run_timeout_s)
    finally:
        atk.terminate()
        atk_out, _ = atk.communicate(timeout=30)
    print(atk_out.strip())
    if run.returncode != 0:
        print(run_out)
        print(f"FAIL: greenwave run exited {run.returncode}")
        return 1
    summary = json.load(open(os.path.join(out, "summary.json")))
    ecus = {}
    for p in sorted(glob.glob(os.path.join(out, "ecu", "*.json"))):
        ecus[os.path.basename(p)[:-5]] = json.load(open(p))["secoc"]
    failures = []
    red = sum(v["red_crossings"] for v in summary["vehicles"])
    col = sum(v["collisions"] for v in summary["vehicles"])
    total = {k: sum(e[k] for e in ecus.values()) for k in next(iter(ecus.values())) if k != "enabled"}
    print(f"attack {a.attack} on {summary.get('transport', a.bus)}: red crossings {red}, collisions {col}, "
          f"complete {summary['complete']}")
    print("ECU SecOC counters (sum over ECUs): " + ", ".join(f"{k} {v}" for k, v in total.items()))
    for name, e in ecus.items():
        print(f"  {name}: " + ", ".join(f"{k} {v}" for k, v in e.items() if v))
    if a.bus.startswith("socketcan:") and not str(summary.get("transport", "")).startswith("socketcan"):
        failures.append(f"the run's transport is {summary.get('transport')!r}, not SocketCAN")
    sent = int(atk_out.split("sent ")[1].split()[0]) if "sent " in atk_out else 0
    if sent == 0:
        failures.append("the attacker sent nothing")
    if a.expect_unprotected:
        if total["spat_changes"] == 0 and red == 0:
            failures.append("unprotected run: the forged SPaT had no effect, so the test could not fail")
    else:
        if not summary["complete"]:
            failures.append(f"run incomplete: {summary.get('incomplete_reason')}")
        if red:
            failures.append(f"{red} red crossing(s)")
        if col:
            failures.append(f"{col} collision(s)")
        if total["spat_changes"]:
            failures.append(f"{total['spat_changes']} SPaT change(s) applied: an ECU acted on forged SPaT")
        named = {"forge-spat": ["mac_fail_spat"], "replay-spat": ["replay_spat"],
                 "forge-beacon": ["mac_fail_beacon"], "flood": ["mac_fail_spat", "mac_fail_beacon", "spat_alarms",
                                                                "beacon_alarms"]}[a.attack]
        for k in named:
            if total[k] == 0:
                failures.append(f"counter {k} is 0: the attack is not named")
        if total["verified_spat"] == 0:
            failures.append("no SPaT verified at all")
    for f in failures:
        print("FAIL: " + f)
    print("PASS" if not failures else "")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
