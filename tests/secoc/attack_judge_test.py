#!/usr/bin/python3
"""The attack test's checks (attack_judge.py) on made-up results: a vehicle whose ECU report
is missing or has no SecOC counters is named, an attacker that was not on every channel at the
release fails the run, and a run that meets every check passes. Exit 0 when all hold."""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from attack_judge import judge  # noqa: E402

COUNTERS = {"enabled": True, "verified_spat": 1773, "verified_beacon": 1723, "mac_fail_spat": 9800,
            "mac_fail_beacon": 0, "replay_spat": 0, "replay_beacon": 0, "unpaired": 0, "no_reference": 1,
            "malformed": 0, "spat_alarms": 1, "beacon_alarms": 0, "spat_alarm_now": True,
            "beacon_alarm_now": False, "spat_changes": 0, "beacons_received": 1723}
ATTACKER_OK = ("attack forge-spat: sent 98212 forged frames on 5 channel(s)\n"
               "attack forge-spat: release heard on 5 of 5 channel(s) (502 hold SimSyncs before it on the first); "
               "forged frames at run ticks 0..17223\n")
ATTACKER_LATE = ("attack forge-spat: sent 2280 forged frames on 5 channel(s)\n"
                 "attack forge-spat: release heard on 3 of 5 channel(s) (0 hold SimSyncs before it on the first); "
                 "forged frames at run ticks 8100..17223; release missed on ubus:atk04 (first Run tick heard 8100); "
                 "release missed on ubus:atk05 (first Run tick heard 8100)\n")
ATTACKER_OLD = "attack forge-spat: sent 2280 forged frames on 5 channel(s)\n"


def results(root, ecu_files):
    """A results folder of a 5-vehicle run; ecu_files: vehicle → the text of ecu/gwNN.json (None: absent)."""
    out = tempfile.mkdtemp(dir=root)
    os.makedirs(os.path.join(out, "ecu"))
    vehicles = [{"red_crossings": 0, "collisions": 0} for _ in range(5)]
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump({"complete": True, "transport": "ubus", "vehicles": vehicles}, f)
    for k in range(1, 6):
        text = ecu_files.get(k, json.dumps({"secoc": COUNTERS}))
        if text is not None:
            with open(os.path.join(out, "ecu", f"gw{k:02}.json"), "w") as f:
                f.write(text)
    return out


def main():
    bad = []

    def check(what, cond):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            bad.append(what)

    with tempfile.TemporaryDirectory() as root:
        _, f = judge(results(root, {}), ATTACKER_OK, "forge-spat", False, "ubus")
        check("a run meeting every check passes", f == [])
        _, f = judge(results(root, {3: None}), ATTACKER_OK, "forge-spat", False, "ubus")
        check("a missing ECU report names its vehicle", any(x.startswith("vehicle 3: no SecOC counters") for x in f))
        _, f = judge(results(root, {2: json.dumps({"counters": {}})}), ATTACKER_OK, "forge-spat", False, "ubus")
        check("a report without SecOC counters names its vehicle", any(x.startswith("vehicle 2:") for x in f))
        _, f = judge(results(root, {5: "{trunc"}), ATTACKER_OK, "forge-spat", False, "ubus")
        check("a truncated report names its vehicle", any(x.startswith("vehicle 5:") for x in f))
        _, f = judge(results(root, {1: None}), ATTACKER_OK, "forge-spat", True, "ubus")
        check("the unprotected control also names a missing report", any(x.startswith("vehicle 1:") for x in f))
        _, f = judge(results(root, {}), ATTACKER_LATE, "forge-spat", False, "ubus")
        check("an attacker that missed the release on a channel fails the run, naming it",
              any("not on every channel at the release" in x and "ubus:atk04" in x for x in f))
        _, f = judge(results(root, {}), ATTACKER_OLD, "forge-spat", False, "ubus")
        check("an attacker that does not say whether it heard the release fails the run",
              any("did not report whether it heard the release" in x for x in f))
    print("PASS" if not bad else f"{len(bad)} check(s) failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
