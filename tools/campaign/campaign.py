#!/usr/bin/python3
"""greenwave fault campaign (docs/campaigns.md).

    tools/campaign/campaign.py SPEC.toml --out DIR [--engine local|dask://HOST:PORT] [--workers N] [--resume]

Draws the faults of every run from the spec's distributions and grids with the master seed
(run i's draws come from its own generator, seeded with "<seed>/<i>", so a run does not depend
on which runs came before it or on the engine), runs `greenwave run --faults … --seed …` for each
(one task per run: a local pool of N workers, or Dask distributed), and writes DIR/campaign.csv
(one row per run, appended as runs finish, sorted at the end; Parquet too if pyarrow is there),
DIR/report.md and the figures."""

import argparse
import csv
import json
import math
import os
import random
import shutil
import signal
import sys
import time
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign_run  # noqa: E402
import campaign_report  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BASE_COLUMNS = ["run", "seed", "status", "exit_code", "error", "faults", "min_gap_m", "min_time_gap_s", "collisions",
                "red_crossings", "stops", "unfinished", "avg_energy_wh", "avg_travel_time_s", "energy_vs_base",
                "time_vs_base", "frames_corrupted", "frames_corrupted_to_ecus", "frames_corrupted_to_host",
                "e2e_rejected_by_ecus", "e2e_rejected_by_host", "frames_dropped", "v2v_lost", "spat_lost",
                "radar_dropouts", "ecu_restarts", "ecu_restarts_recovered", "ecu_restarts_after_route", "spat_changes_detected", "spat_replans",
                "stop_guard_ticks", "gap_guard_ticks", "leader_switches",
                "command_lost_ticks", "wall_s", "replay"]


class SpecError(Exception):
    pass


def fmt_num(x):
    return f"{x:.6g}"


def load_spec(path):
    try:
        with open(path, "rb") as f:
            spec = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{path}: {e}")
    c = spec.get("campaign")
    if not isinstance(c, dict):
        raise SpecError(f"{path}: missing [campaign] table")
    for key in c:
        if key not in ("scenario", "runs", "seed", "transport", "clock", "timeout_s"):
            raise SpecError(f"{path}: [campaign] unknown key '{key}'")
    for key in ("scenario", "runs", "seed"):
        if key not in c:
            raise SpecError(f"{path}: [campaign] needs '{key}'")
    if not isinstance(c["runs"], int) or c["runs"] < 1:
        raise SpecError(f"{path}: [campaign] runs must be an integer >= 1")
    c.setdefault("transport", "inproc")
    c.setdefault("timeout_s", 900)
    c.setdefault("clock", "lockstep")
    if c["clock"] not in ("lockstep", "realtime"):
        raise SpecError(f"{path}: [campaign] clock must be lockstep or realtime, not '{c['clock']}'")
    if c["transport"] not in ("inproc", "ubus"):
        raise SpecError(f"{path}: [campaign] transport must be inproc or ubus, not '{c['transport']}'")
    scen = c["scenario"]
    if scen.endswith(".toml") and not os.path.isabs(scen):
        c["scenario"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), scen))
    faults = spec.get("faults", {})
    for key, d in faults.items():
        if not isinstance(d, dict):
            raise SpecError(f"{path}: [faults] '{key}' must be a table ({{ uniform = [a, b] }}, ...)")
        kinds = [k for k in d if k != "probability"]
        if len(kinds) != 1 or kinds[0] not in ("uniform", "choice", "grid", "value", "window", "restart"):
            raise SpecError(f"{path}: [faults] '{key}': give exactly one of uniform, choice, grid, value, window, "
                            f"restart (and optionally probability)")
        p = d.get("probability", 1.0)
        if not isinstance(p, (int, float)) or not 0 <= p <= 1:
            raise SpecError(f"{path}: [faults] '{key}': probability must be in [0, 1]")
        kind = kinds[0]
        v = d[kind]
        if kind == "uniform" and not (isinstance(v, list) and len(v) == 2 and v[0] <= v[1]):
            raise SpecError(f"{path}: [faults] '{key}': uniform = [min, max] with min <= max")
        if kind in ("choice", "grid") and not (isinstance(v, list) and v):
            raise SpecError(f"{path}: [faults] '{key}': {kind} = [v1, v2, ...]")
        if kind == "window" and not (isinstance(v, dict) and set(v) == {"start", "length"}):
            raise SpecError(f"{path}: [faults] '{key}': window = {{ start = [a, b], length = [c, d] }}")
        if kind == "restart" and not (isinstance(v, dict) and set(v) == {"nodes", "t"}):
            raise SpecError(f"{path}: [faults] '{key}': restart = {{ nodes = [first, last], t = [a, b] }}")
    report = spec.get("report", {})
    axes = report.get("axes", [])
    for a in axes:
        if a not in faults:
            raise SpecError(f"{path}: [report] axes: '{a}' is not a fault of [faults]")
    return c, faults, report


def grid_combos(faults):
    keys = sorted(k for k, d in faults.items() if "grid" in d)
    combos = [{}]
    for k in keys:
        combos = [dict(c, **{k: v}) for c in combos for v in faults[k]["grid"]]
    return combos


def draw_run(faults, master_seed, run, combos):
    """The faults of run `run`: {key: text value or ''} and the spec string. The same number of
    draws is taken for every key whatever is drawn, in sorted key order."""
    rng = random.Random(f"{master_seed}/{run}")
    seed = rng.randrange(1, 2**63)
    combo = combos[run % len(combos)]
    drawn = {}
    for key in sorted(faults):
        d = faults[key]
        present = rng.random() < d.get("probability", 1.0)
        u1, u2 = rng.random(), rng.random()
        if "uniform" in d:
            a, b = d["uniform"]
            val = fmt_num(a + (b - a) * u1)
        elif "choice" in d:
            val = str(d["choice"][min(int(u1 * len(d["choice"])), len(d["choice"]) - 1)])
        elif "grid" in d:
            val = str(combo[key])
        elif "value" in d:
            val = str(d["value"])
        elif "window" in d:
            s0, s1 = d["window"]["start"]
            l0, l1 = d["window"]["length"]
            start = s0 + (s1 - s0) * u1
            length = l0 + (l1 - l0) * u2
            val = f"{fmt_num(start)}:{fmt_num(start + length)}" if length > 1e-3 else ""
        else:  # restart
            n0, n1 = d["restart"]["nodes"]
            t0, t1 = d["restart"]["t"]
            node = n0 + min(int(u1 * (n1 - n0 + 1)), n1 - n0)
            val = f"{node}@{fmt_num(t0 + (t1 - t0) * u2)}"
        drawn[key] = val if present else ""
    spec = ",".join(f"{k}={v}" for k, v in drawn.items() if v != "")
    return seed, drawn, spec


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Progress:
    def __init__(self, total, already):
        self.total, self.done, self.failed, self.t0, self.already = total, already, 0, time.monotonic(), already
        self.tty = sys.stderr.isatty()

    def update(self, row):
        self.done += 1
        if row["status"] != "ok":
            self.failed += 1
        new = self.done - self.already
        el = time.monotonic() - self.t0
        eta = el / new * (self.total - self.done) if new else 0.0
        line = (f"campaign: {self.done}/{self.total} done, {self.failed} failed, elapsed {el / 60:.1f} min, "
                f"ETA {eta / 60:.1f} min")
        sys.stderr.write(("\r" + line) if self.tty else (line + "\n"))
        sys.stderr.flush()

    def finish(self):
        if self.tty:
            sys.stderr.write("\n")


def engine_local(tasks, workers, on_row):
    import concurrent.futures as cf
    # Each run is its own greenwave process; the pool only waits on them.
    with cf.ThreadPoolExecutor(max_workers=workers) as pool:
        futs = [pool.submit(campaign_run.run_one, t) for t in tasks]
        try:
            for f in cf.as_completed(futs):
                on_row(f.result())
        except KeyboardInterrupt:
            for f in futs:
                f.cancel()
            campaign_run.stop_all()  # the runs in flight are not finished rows
            raise


def engine_dask(tasks, address, on_row):
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SpecError("--engine dask:// needs Dask distributed (Debian: python3-distributed; tools/bootstrap)")
    client = Client(address, timeout=30)
    try:
        # The workers import the run function from this file (the binaries are on a shared path).
        client.upload_file(os.path.join(HERE, "campaign_run.py"))
        futs = [client.submit(campaign_run.run_one, t, key=f"greenwave-run-{t['run']}-{t['seed']}", pure=False)
                for t in tasks]
        try:
            for f in as_completed(futs):
                on_row(f.result())
        except KeyboardInterrupt:
            client.cancel(futs)
            raise
    finally:
        client.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description="greenwave fault campaign (docs/campaigns.md)")
    ap.add_argument("spec", help="campaign spec (TOML)")
    ap.add_argument("--out", required=True, help="campaign folder")
    ap.add_argument("--engine", default="local", help="local (default) or dask://HOST:PORT")
    ap.add_argument("--workers", type=int, default=None, help="local engine: parallel runs (default: CPU count)")
    ap.add_argument("--resume", action="store_true", help="keep the rows in OUT/campaign.csv and run only the others")
    ap.add_argument("--greenwave", default=None, help="the greenwave binary (default: build/release, then build/dev)")
    args = ap.parse_args(argv)
    try:
        return run_campaign(args)
    except SpecError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2


def find_greenwave(arg):
    if arg:
        return os.path.abspath(arg)
    root = os.path.dirname(os.path.dirname(HERE))
    for d in ("release", "dev"):
        p = os.path.join(root, "build", d, "sim_host", "cli", "greenwave")
        if os.access(p, os.X_OK):
            return p
    p = shutil.which("greenwave")
    if p:
        return p
    raise SpecError("cannot find the greenwave binary (build it, or pass --greenwave PATH)")


def run_campaign(args):
    if args.engine != "local" and not args.engine.startswith("dask://"):
        raise SpecError(f"--engine must be local or dask://HOST:PORT, not '{args.engine}'")
    if args.workers is not None and args.engine != "local":
        raise SpecError("--workers applies to the local engine; a Dask cluster has its own workers")
    if args.workers is not None and args.workers < 1:
        raise SpecError("--workers must be >= 1")
    c, faults, report = load_spec(args.spec)
    greenwave = find_greenwave(args.greenwave)
    out = os.path.abspath(args.out)
    csv_path = os.path.join(out, "campaign.csv")
    if os.path.exists(csv_path) and not args.resume:
        raise SpecError(f"{csv_path} exists: pass --resume to continue that campaign, or choose another --out")
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    combos = grid_combos(faults)
    columns = BASE_COLUMNS[:6] + [f"fault:{k}" for k in sorted(faults)] + BASE_COLUMNS[6:]

    # The fault-free run every row is compared with (energy, time).
    base_dir = os.path.join(out, "baseline")
    base_task = {"run": -1, "seed": 1, "scenario": c["scenario"], "transport": c["transport"], "clock": c["clock"], "faults": "",
                 "out": base_dir, "greenwave": greenwave, "timeout_s": max(c["timeout_s"], 600),
                 "ubus_dir": os.path.join(out, "ubus", "baseline") if c["transport"] == "ubus" else ""}
    if not os.path.exists(os.path.join(base_dir, "summary.json")):
        b = campaign_run.run_one(base_task)
        if b["status"] != "ok":
            raise SpecError(f"the fault-free baseline run failed: {b['error']} (see {base_dir}/run.log)")
    with open(os.path.join(base_dir, "summary.json")) as f:
        bsum = json.load(f)["platoon"]

    rows = read_rows(csv_path) if args.resume else []
    done = {int(r["run"]) for r in rows}
    tasks, drawn_by_run = [], {}
    for i in range(c["runs"]):
        seed, drawn, spec = draw_run(faults, c["seed"], i, combos)
        drawn_by_run[i] = drawn
        if i in done:
            continue
        tasks.append({"run": i, "seed": seed, "scenario": c["scenario"], "transport": c["transport"], "clock": c["clock"], "faults": spec,
                      "out": os.path.join(out, "runs", f"{i:04d}"), "greenwave": greenwave,
                      "timeout_s": c["timeout_s"],
                      "ubus_dir": os.path.join(out, "ubus", f"{i:04d}") if c["transport"] == "ubus" else ""})
    new_file = not os.path.exists(csv_path)
    fcsv = open(csv_path, "a", newline="")
    w = csv.DictWriter(fcsv, fieldnames=columns, extrasaction="ignore")
    if new_file:
        w.writeheader()
    prog = Progress(c["runs"], len(done))

    def on_row(row):
        for k, v in drawn_by_run[row["run"]].items():
            row[f"fault:{k}"] = v
        # The replay runs from the campaign folder (the row does not depend on where that is).
        row["replay"] = row["replay"].replace(out + "/", "")
        if isinstance(row.get("avg_energy_wh"), float):
            row["energy_vs_base"] = fmt_num(row["avg_energy_wh"] / bsum["avg_energy_wh"] - 1.0)
            row["time_vs_base"] = fmt_num(row["avg_travel_time_s"] / bsum["avg_travel_time_s"] - 1.0)
        for k in ("min_gap_m", "min_time_gap_s", "avg_energy_wh", "avg_travel_time_s"):
            if isinstance(row.get(k), float):
                row[k] = "nan" if math.isnan(row[k]) else fmt_num(row[k])
        w.writerow(row)
        fcsv.flush()
        os.fsync(fcsv.fileno())
        rows.append({k: str(row.get(k, "")) for k in columns})
        prog.update(row)

    interrupted = False
    try:
        if tasks:
            if args.engine == "local":
                engine_local(tasks, args.workers or os.cpu_count() or 1, on_row)
            else:
                engine_dask(tasks, "tcp://" + args.engine[len("dask://"):], on_row)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        prog.finish()
        fcsv.close()
    rows.sort(key=lambda r: int(r["run"]))
    if not interrupted:
        tmp = csv_path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w2 = csv.DictWriter(f, fieldnames=columns)
            w2.writeheader()
            w2.writerows(rows)
        os.replace(tmp, csv_path)
        try:
            import pyarrow
            import pyarrow.csv
            import pyarrow.parquet
            pyarrow.parquet.write_table(pyarrow.csv.read_csv(csv_path), os.path.join(out, "campaign.parquet"))
        except ImportError:
            pass
    campaign_report.write_report(out, c, faults, report, rows, bsum, interrupted)
    print(f"campaign: {len(rows)} of {c['runs']} runs in {csv_path}; report {os.path.join(out, 'report.md')}")
    if interrupted:
        print("campaign: interrupted; every finished row is kept (rerun with --resume)", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    sys.exit(main())
