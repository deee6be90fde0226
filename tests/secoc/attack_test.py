#!/usr/bin/python3
"""SecOC attack test: a greenwave run (ECU processes + host on ubus or real SocketCAN, lockstep)
with an attacker process (greenwave-attack) on the same channels, then the checks of docs/secoc.md:
no red crossing, no collision, no ECU acted on the forged input (no SPaT change applied; the
SPaT of the scenario is the calibrated one), and the ECU counters name the attack.

The attack must cover the whole run phase whatever the speed of the run: the attacker joins
each channel during the planning phase and reports that it heard the release there (Hold
SimSyncs, then Run tick 0) — else the test fails, naming the channel; its pace is in bus time
(greenwave-attack --every-ticks, its default). Every vehicle of the run must have its ECU
report (ecu/gwNN.json with its SecOC counters), else the test fails naming the vehicle.

  attack_test.py --greenwave G --attacker A --scenario S --attack NAME [--expect-unprotected]
                 [--bus ubus | socketcan:PREFIX] [--run-timeout-s T] [-- attacker args]

--bus socketcan:PREFIX: the run's channels are the interfaces PREFIX1 … PREFIXn (they must
exist, e.g. vcan1 … vcan5 in the VM, tests/vm/secoc_attack_vcan.sh); the attacker opens the
same interfaces once every ECU printed that it opened its own (and --join-after-s more, default 0).
Default ubus: its own namespace (atk-<attack>) in a private GREENWAVE_UBUS_DIR, so tests beside
it share nothing with it; the attacker is started with the run and joins each channel as soon
as the run's ECU has (greenwave-attack waits for it).

--expect-unprotected: the scenario has no [secoc]; the test then asserts the attack WORKS
(some ECU applied the forged SPaT), which shows the checks can fail.
Exit 0 on pass, 1 on a failed check (each printed), 2 on a setup error."""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

from attack_judge import NAMED, judge


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--greenwave", required=True)
    ap.add_argument("--attacker", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--attack", required=True, choices=sorted(NAMED))
    ap.add_argument("--vehicles", type=int, default=5)
    ap.add_argument("--channels", default="", help="1-based channels to attack, comma separated (default all)")
    ap.add_argument("--expect-unprotected", action="store_true")
    ap.add_argument("--join-after-s", type=float, default=None,
                    help="socketcan: the attacker joins this long after every ECU joined (default 0)")
    ap.add_argument("--bus", default="ubus", help="ubus (default) or socketcan:PREFIX")
    ap.add_argument("--run-timeout-s", type=float, default=500.0, help="the greenwave run must end within this")
    ap.add_argument("rest", nargs="*")
    a = ap.parse_args()
    if a.bus == "ubus":
        if a.join_after_s is not None:
            print("attack_test: --join-after-s applies to --bus socketcan:PREFIX only (on ubus the attacker "
                  "joins each channel right after its ECU)")
            return 2
        ns = f"atk-{a.attack}"
        run_bus, chan_uri = f"ubus:{ns}", lambda k: f"ubus:{ns}{k:02}"
    elif a.bus.startswith("socketcan:") and len(a.bus) > len("socketcan:"):
        run_bus, chan_uri = a.bus, lambda k: f"{a.bus}{k}"
    else:
        print(f"attack_test: --bus {a.bus}: expected ubus or socketcan:PREFIX")
        return 2
    tmp = tempfile.mkdtemp(prefix="gw-secoc-")
    env = dict(os.environ, GREENWAVE_UBUS_DIR=os.path.join(tmp, "ubus"))
    os.makedirs(env["GREENWAVE_UBUS_DIR"])
    out = os.path.join(tmp, "run")
    run = subprocess.Popen([a.greenwave, "run", "--scenario", a.scenario, "--bus", run_bus, "--out", out,
                            "--no-plots", "--progress", "0"], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    chans = [int(c) for c in a.channels.split(",")] if a.channels else range(1, a.vehicles + 1)
    # The attacker joins the running bus: one that joined before the ECUs would be counted as a
    # node by the host's wait for its ECUs (ubus counts a channel's nodes, SocketCAN its
    # receivers), and the ECU joining after it would miss the first SimSync. On ubus
    # greenwave-attack waits for each channel's ECU itself; on SocketCAN it cannot tell, so the
    # test waits until every ECU printed its first line, which it does after it opened its port
    # (ecu/gwNN.out, in the folder the run writes beside --out until it finishes).
    if a.bus != "ubus":
        def joined(k):
            try:
                return "greenwave-ecu node" in open(os.path.join(f"{out}.partial-{run.pid}", "ecu", f"gw{k:02}.out")).read()
            except OSError:
                return False
        deadline = time.time() + 120
        while not all(joined(k) for k in range(1, a.vehicles + 1)):
            if time.time() > deadline or run.poll() is not None:
                run.kill()
                print(run.communicate()[0])
                print("attack_test: setup: the ECUs did not all open their interfaces within 120 s")
                return 2
            time.sleep(0.05)
        time.sleep(a.join_after_s or 0.0)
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
        print(f"FAIL: greenwave run exited {run.returncode} (run and ubus files kept in {tmp})")
        return 1
    lines, failures = judge(out, atk_out, a.attack, a.expect_unprotected, a.bus)
    print("\n".join(lines))
    for f in failures:
        print("FAIL: " + f)
    if failures:
        print(f"(run and ubus files kept in {tmp})")
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
