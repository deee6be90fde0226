#!/usr/bin/python3
"""report.md and the figures of a fault campaign, from its rows (campaign.py)."""

import math
import os
import sys

sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))  # tools/plot_style.py


def _f(r, k):
    try:
        v = float(r.get(k, ""))
        return v if not math.isnan(v) else None
    except ValueError:
        return None


def _i(r, k):
    try:
        return int(float(r.get(k, "")))
    except ValueError:
        return 0


def safe(r):
    return r["status"] == "ok" and _i(r, "collisions") == 0 and _i(r, "red_crossings") == 0


def _axis_value(r, key):
    """Numeric value of a drawn fault for plotting: the number, a window's length, a restart's
    time; 0 when the fault was not drawn in the run."""
    v = r.get(f"fault:{key}", "")
    if v == "":
        return 0.0
    if "@" in v:
        return float(v.split("@")[1])
    if ":" in v:
        a, b = v.split(":")[:2]
        return float(b) - float(a)
    try:
        return float(v)
    except ValueError:
        return 0.0


def figure_objects(rows, axes, plt):
    """{file name: figure}: min gap against each V2V fault, and the safe map of two axes. Safe
    and unsafe runs differ in marker shape and colour (tools/plot_style.py), not by red/green."""
    from plot_style import OUTCOME
    made = {}
    ok = [r for r in rows if _f(r, "min_gap_m") is not None]
    v2v = [k for k in ("v2v.loss", "v2v.latency_ms") if any(f"fault:{k}" in r for r in rows)]
    if ok and v2v:
        fig, axs = plt.subplots(1, len(v2v), figsize=(6 * len(v2v), 4.2), squeeze=False)
        for ax, k in zip(axs[0], v2v):
            for flag, lab in ((True, "safe"), (False, "collision / red crossing / failed")):
                sel = [r for r in ok if safe(r) == flag]
                colour, marker = OUTCOME[flag]
                ax.scatter([_axis_value(r, k) for r in sel], [_f(r, "min_gap_m") for r in sel], c=colour, marker=marker,
                           s=22, label=f"{lab} ({len(sel)})")
            ax.axhline(0.0, color="k", lw=0.8)
            ax.set_xlabel(k + (" [-]" if k == "v2v.loss" else " [ms]"))
            ax.set_ylabel("min bumper gap in the platoon [m]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        axs[0][0].set_title("min gap per run", fontsize=9, loc="left")
        fig.tight_layout()
        made["fig_min_gap_vs_v2v.png"] = fig
    if len(axes) == 2:
        fig, ax = plt.subplots(figsize=(6.4, 5))
        for flag, lab in ((True, "safe"), (False, "unsafe / failed")):
            sel = [r for r in rows if safe(r) == flag]
            colour, marker = OUTCOME[flag]
            ax.scatter([_axis_value(r, axes[0]) for r in sel], [_axis_value(r, axes[1]) for r in sel], c=colour,
                       marker=marker, s=28, label=f"{lab} ({len(sel)})")
        ax.set_xlabel(axes[0])
        ax.set_ylabel(axes[1])
        ax.set_title("safe = run completed, no collision, no red crossing", fontsize=9)
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        made["fig_safe_map.png"] = fig
    return made


def figures(out, rows, axes):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    made = []
    for name, fig in figure_objects(rows, axes, plt).items():
        fig.savefig(os.path.join(out, name), dpi=120)
        plt.close(fig)
        made.append(name)
    return made


def write_report(out, c, faults, report, rows, base, interrupted):
    axes = report.get("axes", [])
    figs = figures(out, rows, axes)
    n = len(rows)
    okrows = [r for r in rows if r["status"] == "ok"]
    status = {}
    for r in rows:
        status[r["status"]] = status.get(r["status"], 0) + 1
    coll = sum(_i(r, "collisions") for r in rows)
    red = sum(_i(r, "red_crossings") for r in rows)
    corrupted = sum(_i(r, "frames_corrupted") for r in rows)
    to_ecus = sum(_i(r, "frames_corrupted_to_ecus") for r in rows)
    to_host = sum(_i(r, "frames_corrupted_to_host") for r in rows)
    rej_ecus = sum(_i(r, "e2e_rejected_by_ecus") for r in rows)
    rej_host = sum(_i(r, "e2e_rejected_by_host") for r in rows)
    undetected_runs = [r for r in rows if _i(r, "e2e_rejected_by_ecus") < _i(r, "frames_corrupted_to_ecus")
                       or _i(r, "e2e_rejected_by_host") < _i(r, "frames_corrupted_to_host")]
    restarts = sum(_i(r, "ecu_restarts") for r in rows)
    recovered = sum(_i(r, "ecu_restarts_recovered") for r in rows if safe(r))
    after_route = sum(_i(r, "ecu_restarts_after_route") for r in rows)
    gaps = sorted(g for g in (_f(r, "min_gap_m") for r in okrows) if g is not None)

    def pct(p):
        if not gaps:
            return float("nan")
        return gaps[min(len(gaps) - 1, int(round(p / 100 * (len(gaps) - 1))))]

    L = [f"# Fault campaign: {c['scenario']}, {n} of {c['runs']} runs" + (" (interrupted)" if interrupted else ""), ""]
    L += [f"Master seed {c['seed']}, transport {c['transport']}, timeout {c['timeout_s']} s per run. Faults drawn per run:",
          ""]
    for k in sorted(faults):
        d = dict(faults[k])
        L.append(f"- `{k}`: {d}")
    L += ["", "| | |", "|---|---|", f"| runs | {n} ({', '.join(f'{v} {k}' for k, v in sorted(status.items()))}) |",
          f"| safe runs (completed, no collision, no red crossing) | {sum(1 for r in rows if safe(r))} |",
          f"| collisions | {coll} (in {sum(1 for r in rows if _i(r, 'collisions') > 0)} runs) |",
          f"| red crossings | {red} (in {sum(1 for r in rows if _i(r, 'red_crossings') > 0)} runs) |",
          f"| unfinished vehicles (route end not reached by t_max) | {sum(_i(r, 'unfinished') for r in rows)} |",
          f"| corrupted E2E-protected frames injected | {corrupted} ({to_ecus} to the ECUs, {to_host} to the host) |",
          f"| E2E rejections (WRONGCRC + REPEATED/WRONGSEQUENCE) | by the ECUs {rej_ecus}, by the host {rej_host} |",
          f"| runs where a receiver rejected fewer frames than were corrupted | {len(undetected_runs)} |",
          f"| ECU restarts | {restarts}, recovered (back under ACC/CACC/DP control, run safe) {recovered}; "
          f"{after_route} of the {restarts} came after the vehicle had reached the route end |",
          f"| min gap [m] over completed runs | min {pct(0):.2f}, p5 {pct(5):.2f}, median {pct(50):.2f}, "
          f"p95 {pct(95):.2f}, max {pct(100):.2f} |",
          f"| fault-free run | energy {base['avg_energy_wh']:.2f} Wh/veh, time {base['avg_travel_time_s']:.2f} s/veh |", ""]
    if gaps:
        lo, hi = math.floor(min(gaps)), math.ceil(max(gaps) + 1e-9)
        step = max(0.25, (hi - lo) / 10)
        L += ["Min-gap distribution (completed runs):", "", "| min gap [m] | runs |", "|---|---|"]
        b = lo
        while b < hi:
            cnt = sum(1 for g in gaps if b <= g < b + step)
            L.append(f"| {b:.2f} – {b + step:.2f} | {cnt} {'#' * cnt} |")
            b += step
        L.append("")
    for f in figs:
        L += [f"![{f}]({f})", ""]
    worst = sorted(rows, key=lambda r: (safe(r), _f(r, "min_gap_m") if _f(r, "min_gap_m") is not None else -1e9))[:10]
    L += ["## Worst runs (unsafe first, then smallest min gap)", "", "Replay from this folder:", ""]
    L += ["| run | status | min gap [m] | coll | red | faults | replay |", "|---|---|---|---|---|---|---|"]
    for r in worst:
        L.append(f"| {r['run']} | {r['status']}{(': ' + r['error']) if r['error'] else ''} | {r['min_gap_m']} | "
                 f"{r['collisions']} | {r['red_crossings']} | `{r['faults']}` | `{r['replay']}` |")
    L.append("")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(L))
