"""The checks of an attack run (docs/secoc.md "Attack tests"), apart from running it, so that
tests/secoc/attack_judge_test.py can call them on made-up results.

judge(out, atk_out, attack, expect_unprotected, bus) reads the run's results folder `out`
(summary.json, ecu/gwNN.json) and the attacker's output, and returns (report lines, failures)."""
import json
import os
import re

# The counters that name each attack on a protected run.
NAMED = {"forge-spat": ["mac_fail_spat"], "replay-spat": ["replay_spat"], "forge-beacon": ["mac_fail_beacon"],
         "flood": ["mac_fail_spat", "mac_fail_beacon", "spat_alarms", "beacon_alarms"]}


def ecu_counters(out, vehicles):
    """Every vehicle's SecOC counters, and a failure naming each vehicle whose report lacks them:
    a sum over the reports found would silently leave a vehicle out."""
    ecus, failures = {}, []
    for k in range(1, vehicles + 1):
        name = f"gw{k:02}"
        path = os.path.join(out, "ecu", f"{name}.json")
        try:
            with open(path) as f:
                counters = json.load(f)["secoc"]
            if not isinstance(counters, dict):
                raise ValueError("'secoc' is not an object")
            ecus[name] = counters
        except (OSError, ValueError, KeyError) as e:
            failures.append(f"vehicle {k}: no SecOC counters in its ECU report ecu/{name}.json ({e!r})")
    return ecus, failures


def release_failures(atk_out):
    """The attack covers the run phase from its release on every attacked channel: the attacker
    says on how many channels it heard the release (greenwave-attack's second line)."""
    m = re.search(r"release heard on (\d+) of (\d+) channel", atk_out)
    if not m:
        return ["the attacker did not report whether it heard the release"]
    if m.group(1) != m.group(2) or int(m.group(2)) == 0:
        return ["the attacker was not on every channel at the release, so the attack did not cover the run: "
                + atk_out.split("release heard on", 1)[1].strip()]
    return []


def judge(out, atk_out, attack, expect_unprotected, bus):
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    lines = []
    ecus, failures = ecu_counters(out, len(summary["vehicles"]))
    red = sum(v["red_crossings"] for v in summary["vehicles"])
    col = sum(v["collisions"] for v in summary["vehicles"])
    keys = sorted({k for e in ecus.values() for k in e if k != "enabled"})
    total = {k: sum(e.get(k, 0) for e in ecus.values()) for k in keys}
    lines.append(f"attack {attack} on {summary.get('transport', bus)}: red crossings {red}, collisions {col}, "
                 f"complete {summary['complete']}")
    lines.append("ECU SecOC counters (sum over ECUs): " + ", ".join(f"{k} {v}" for k, v in total.items()))
    for name, e in ecus.items():
        lines.append(f"  {name}: " + (", ".join(f"{k} {v}" for k, v in e.items() if v) or "every counter 0"))
    if bus.startswith("socketcan:") and not str(summary.get("transport", "")).startswith("socketcan"):
        failures.append(f"the run's transport is {summary.get('transport')!r}, not SocketCAN")
    sent = int(atk_out.split("sent ")[1].split()[0]) if "sent " in atk_out else 0
    if sent == 0:
        failures.append("the attacker sent nothing")
    failures += release_failures(atk_out)
    if expect_unprotected:
        if total.get("spat_changes", 0) == 0 and red == 0:
            failures.append("unprotected run: the forged SPaT had no effect, so the test could not fail")
        return lines, failures
    if not summary["complete"]:
        failures.append(f"run incomplete: {summary.get('incomplete_reason')}")
    if red:
        failures.append(f"{red} red crossing(s)")
    if col:
        failures.append(f"{col} collision(s)")
    if total.get("spat_changes", 0):
        failures.append(f"{total['spat_changes']} SPaT change(s) applied: an ECU acted on forged SPaT")
    for k in NAMED[attack]:
        if total.get(k, 0) == 0:
            failures.append(f"counter {k} is 0: the attack is not named")
    if total.get("verified_spat", 0) == 0:
        failures.append("no SPaT verified at all")
    return lines, failures
