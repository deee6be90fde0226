#!/usr/bin/python3
"""One run of a fault campaign: draws nothing, decides nothing — it runs `greenwave run` with
the faults and seed it is given and turns the results folder into one CSV row. The engines
(local pool, Dask workers) call run_one(); it only needs the greenwave binary at the same
path on every worker (docs/campaigns.md "Engines")."""

import glob
import json
import os
import shlex
import shutil
import signal
import subprocess
import time


# The greenwave processes this process is waiting on (the local engine ends them on an interrupt).
RUNNING = set()


def stop_all():
    for p in list(RUNNING):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def replay_command(task):
    return " ".join(
        shlex.quote(a)
        for a in ["greenwave", "run", "--scenario", task["scenario"], "--out", task["out"], "--bus",
                  task["transport"]] + (["--clock", task["clock"]] if task.get("clock", "lockstep") != "lockstep" else []) +
        (["--seed", str(task["seed"]), "--faults", task["faults"]] if task["faults"] else []))


def _vehicle_metrics(summary):
    vs = summary["vehicles"]

    def finite(xs):
        return [x for x in xs if isinstance(x, (int, float))]

    gaps = finite([v.get("min_gap_m") for v in vs])
    tgaps = finite([v.get("min_time_gap_s") for v in vs])
    return {
        "min_gap_m": min(gaps) if gaps else float("nan"),
        "min_time_gap_s": min(tgaps) if tgaps else float("nan"),
        "collisions": sum(int(v.get("collisions", 0)) for v in vs),
        "red_crossings": sum(int(v.get("red_crossings", 0)) for v in vs),
        "stops": sum(int(v.get("stops", 0)) for v in vs),
        "unfinished": sum(0 if v.get("finished", False) else 1 for v in vs),
        "avg_energy_wh": summary["platoon"]["avg_energy_wh"],
        "avg_travel_time_s": summary["platoon"]["avg_travel_time_s"],
    }


def run_one(task):
    """task: dict(run, seed, scenario, transport, clock, faults, out, greenwave, timeout_s).
    Returns the row (dict); never raises for a failed, crashed or hung run, nor for a full disk."""
    try:
        return _run_one(task)
    except OSError as e:
        return {"run": task["run"], "seed": task["seed"], "faults": task["faults"], "status": "failed",
                "exit_code": -1, "error": f"campaign: {e}", "wall_s": 0.0, "replay": replay_command(task)}


def _collect_output(out, log_path):
    """greenwave writes beside OUT and moves its folder into place only when the run finishes; a
    failed run leaves it in OUT.incomplete, a killed one in OUT.partial-<pid>. The campaign's row
    folder is OUT whatever happened (the row says how the run ended): whatever the run wrote
    goes there, with its log as run.log."""
    for left in [out + ".incomplete"] + sorted(glob.glob(glob.escape(out) + ".partial-*")):
        if os.path.isdir(left):
            shutil.rmtree(out, ignore_errors=True)
            os.rename(left, out)
            break
    os.makedirs(out, exist_ok=True)
    os.replace(log_path, os.path.join(out, "run.log"))


def _run_one(task):
    row = {"run": task["run"], "seed": task["seed"], "faults": task["faults"], "status": "ok", "exit_code": 0,
           "error": "", "wall_s": 0.0, "replay": replay_command(task)}
    # The row's folder is the campaign's own: a run not in the CSV (again after --resume) starts
    # from nothing.
    shutil.rmtree(task["out"], ignore_errors=True)
    os.makedirs(os.path.dirname(task["out"]), exist_ok=True)
    # The log goes beside OUT while the run writes its folder (greenwave replaces OUT whole).
    log_path = task["out"] + ".log"
    cmd = [task["greenwave"], "run", "--scenario", task["scenario"], "--out", task["out"], "--bus", task["transport"],
           "--no-plots", "--progress", "0"]
    if task.get("clock", "lockstep") != "lockstep":
        cmd += ["--clock", task["clock"]]
    if task["faults"]:  # the seed draws the faults; a fault-free run takes none (greenwave refuses it)
        cmd += ["--seed", str(task["seed"]), "--faults", task["faults"]]
    env = dict(os.environ)
    if task.get("ubus_dir"):
        env["GREENWAVE_UBUS_DIR"] = task["ubus_dir"]
        os.makedirs(task["ubus_dir"], exist_ok=True)
    t0 = time.monotonic()
    with open(log_path, "w") as log:
        # Its own process group: a timeout ends the run and every ECU process it started.
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        RUNNING.add(p)
        try:
            rc = p.wait(timeout=task["timeout_s"])
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            rc = None
        finally:
            RUNNING.discard(p)
    _collect_output(task["out"], log_path)
    row["wall_s"] = round(time.monotonic() - t0, 3)
    if rc is None:
        row.update(status="timeout", exit_code=-1, error=f"no result within {task['timeout_s']} s")
    elif rc < 0:
        row.update(status="crash", exit_code=rc, error=f"killed by signal {-rc}")
    elif rc != 0:
        row.update(status="failed", exit_code=rc)
        try:
            with open(os.path.join(task["out"], "run.log")) as f:
                lines = [l.strip() for l in f if "greenwave:" in l]
            row["error"] = lines[0] if lines else f"exit code {rc}"
        except OSError:
            row["error"] = f"exit code {rc}"
    finished_at = {}  # vehicle index -> time it reached the route end
    try:
        with open(os.path.join(task["out"], "summary.json")) as f:
            summary = json.load(f)
        row.update(_vehicle_metrics(summary))
        finished_at = {v["index"]: v["travel_time_s"] for v in summary.get("vehicles", [])
                       if v.get("finished") and v.get("travel_time_s") is not None}
    except (OSError, ValueError, KeyError):
        pass
    try:
        with open(os.path.join(task["out"], "bus_report.json")) as f:
            rep = json.load(f)
        inj = (rep.get("faults") or {}).get("injected") or {}
        corrupted = sum((inj.get(d) or {}).get("corrupted", 0) for d in ("host_to_ecu", "ecu_to_host"))
        rej = rep.get("e2e_rejected") or {}
        by_ecus = rej.get("by_ecus") or {}
        by_host = rej.get("by_host") or {}
        row["frames_corrupted"] = corrupted
        row["frames_corrupted_to_ecus"] = (inj.get("host_to_ecu") or {}).get("corrupted", 0)
        row["frames_corrupted_to_host"] = (inj.get("ecu_to_host") or {}).get("corrupted", 0)
        # With SecOC a corrupted SPaT / beacon is dropped by the SecOC gate, before E2E.
        row["e2e_rejected_by_ecus"] = (by_ecus.get("bad_crc", 0) + by_ecus.get("bad_sequence", 0) +
                                       by_ecus.get("secoc", 0)) if by_ecus else ""
        row["e2e_rejected_by_host"] = by_host.get("bad_crc", 0) + by_host.get("bad_sequence", 0)
        row["frames_dropped"] = sum((inj.get(d) or {}).get("dropped", 0) for d in ("host_to_ecu", "ecu_to_host"))
        row["v2v_lost"] = rep.get("v2v", {}).get("lost", 0) + inj.get("v2v_burst_lost", 0)
        row["spat_lost"] = inj.get("spat_lost", 0)
        row["radar_dropouts"] = inj.get("radar_dropouts", 0)
        restarts = rep.get("restarts") or []
        row["ecu_restarts"] = len(restarts)
        row["ecu_restarts_recovered"] = sum(1 for r in restarts if r.get("controlled_t_s", -1) >= 0)
        # Restarts after the vehicle reached the route end: nothing is left to plan or follow.
        row["ecu_restarts_after_route"] = sum(
            1 for r in restarts if r.get("node") in finished_at and r.get("t_s", 0) >= finished_at[r["node"]])
        # SPaT phase change: ECUs that confirmed it, and the re-plans it caused; the drivelines'
        # command supervision: periods braked for want of a SpeedCommand.
        ecus = rep.get("ecus") or []
        counters = [((e.get("timing") or {}).get("counters") or {}) for e in ecus]
        row["spat_changes_detected"] = sum(1 for c in counters if c.get("spat_changes", 0) > 0)
        row["spat_replans"] = sum(int(c.get("spat_replans", 0)) for c in counters)
        # Periods in which a guard lowered a command: the stop-line guard, the gap guard.
        row["stop_guard_ticks"] = sum(int(c.get("spat_guard_ticks", 0)) for c in counters)
        row["gap_guard_ticks"] = sum(int(c.get("gap_guard_ticks", 0)) for c in counters)
        row["leader_switches"] = sum(int(c.get("leader_switches", 0)) for c in counters)
        row["command_lost_ticks"] = sum(int(e.get("command_lost_ticks", 0)) for e in ecus)
    except (OSError, ValueError):
        pass
    if not task.get("keep_traces"):
        # A paper-II run's candump logs are ≈ 200 MB: the row needs none of them.
        shutil.rmtree(os.path.join(task["out"], "can"), ignore_errors=True)
    return row
