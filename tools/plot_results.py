#!/usr/bin/python3
"""Figures of a greenwave results folder, like the paper's Fig. 3-6.

Reads <dir>/summary.json and <dir>/timeseries/vehicle_NN.csv and writes
  <dir>/fig_position_time.png  position over time, red phases as hatched bands at each light (Fig. 3/5 top)
  <dir>/fig_speed.png          speed over time (Fig. 3/5 middle)
  <dir>/fig_acceleration.png   acceleration over time (Fig. 3/5 bottom); the curves are the 10 Hz
                               samples of timeseries/, the box names the max |a| of summary.txt
                               (every control period) and any peak that falls between samples
  <dir>/fig_energy.png         energy per vehicle, leaders hatched (Fig. 4/6)
Each vehicle has its own colour and dash (tools/plot_style.py: colour-blind safe, 21 distinct);
leaders carry a marker on their line: o the first vehicle, ^ a Condition-1 leader, s a heavy
vehicle leading by Condition 2.
Usage: /usr/bin/python3 tools/plot_results.py <results dir>
Exit 2 on a missing or malformed results folder (message names the file).
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from plot_style import LEADER_BAR, LEADER_MARKER, RED_PHASE, line_style  # noqa: E402

LEADER_LINE_WIDTH = 2.0
FOLLOWER_LINE_WIDTH = 0.9
LEADER_MARKS = 8  # markers along a leader's line


def fail(msg):
    print(f"plot_results: {msg}", file=sys.stderr)
    sys.exit(2)


def load(dir_):
    path = os.path.join(dir_, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    series = []
    for v in summary.get("vehicles", []):
        p = os.path.join(dir_, "timeseries", f"vehicle_{v['index']:02d}.csv")
        cols = {"t_s": [], "s_m": [], "v_mps": [], "a_mps2": []}
        try:
            with open(p) as f:
                for lineno, row in enumerate(csv.DictReader(f), start=2):
                    try:
                        for k in cols:
                            cols[k].append(float(row[k]))
                    except (KeyError, TypeError, ValueError):
                        fail(f"{p}:{lineno}: malformed row")
        except OSError as e:
            fail(f"{p}: {e}")
        series.append(cols)
    return summary, series


# A vehicle's max |a| (summary.json, every control period) this far above its largest plotted
# sample is named in the acceleration figure: sampling a smooth curve at 10 Hz hides less
# (<= 0.21 m/s^2 on the paper runs and their SUMO baselines); a one-step speed jump such as
# SUMO's emergency stop hides far more.
UNSAMPLED_PEAK_MPS2 = 1.0


def acceleration_box(ax, vehicles, series):
    """Writes what the table says about |a| into the figure, so the two agree: the platoon's
    max |a| over every control period, and each peak the 10 Hz samples do not show."""
    if not any("max_abs_accel_mps2" in v for v in vehicles):
        return []  # a summary without the table's max |a| (hand-made in tests): no box
    top = max(vehicles, key=lambda v: v.get("max_abs_accel_mps2", 0.0))
    lines = [f"max |a| over every control period (summary.txt): {top['max_abs_accel_mps2']:.2f} m/s² "
             f"(vehicle {top['index']}); curves: 10 Hz samples"]
    for v, s in zip(vehicles, series):
        shown = max((abs(a) for a in s["a_mps2"]), default=0.0)
        peak = v.get("max_abs_accel_mps2", 0.0)
        if peak > shown + UNSAMPLED_PEAK_MPS2:
            note = v.get("note", "")
            lines.append(f"vehicle {v['index']}: {peak:.2f} m/s² between the samples (largest sample {shown:.2f})"
                         + (f" — {note}" if note else ""))
    ax.text(0.01, 0.99, "\n".join(lines), transform=ax.transAxes, va="top", ha="left", fontsize=7, wrap=True,
            bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.85})
    return lines[1:]


def role(v):
    """L (leader), HC (the heavy vehicle as a new leader) or F (follower), as summary.txt."""
    return "F" if v["role"] == "follower" else ("HC" if v["class"] == "heavy" else "L")


def label(v):
    reason = {"condition1": " C1", "condition2": " C2"}.get(v.get("reason", ""), "")
    return f"{v['index']} {role(v)}{reason if v['role'] == 'leader' else ''}"


def vehicle_style(v, n_points):
    """Line keywords of vehicle v: its own colour and dash; a leader thicker, with markers."""
    st = dict(line_style(v["index"] - 1), label=label(v))
    if v["role"] == "leader":
        st.update(lw=LEADER_LINE_WIDTH, marker=LEADER_MARKER.get(v.get("reason"), "o"), markersize=6,
                  markevery=max(1, n_points // LEADER_MARKS), markeredgecolor="black", markeredgewidth=0.6)
    else:
        st.update(lw=FOLLOWER_LINE_WIDTH)
    return st


def draw_vehicles(ax, vehicles, series, key, scale=1.0):
    for v, s in zip(vehicles, series):
        ax.plot(s["t_s"], [x * scale for x in s[key]], **vehicle_style(v, len(s["t_s"])))


def draw_lights(ax, summary, t_end):
    """Each light's red phases as hatched bands at its stop line (±0.6 % of the route)."""
    half = 0.006 * summary.get("route_length_m", 600.0)
    drawn = False
    for light in summary.get("lights", []):
        cycle = light["green_s"] + light["red_s"]
        t = light["offset_s"] + light["green_s"] - cycle * (1 + int(light["offset_s"] // cycle))
        while t < t_end:
            t0, t1 = max(t, 0), min(t + light["red_s"], t_end)
            if t1 > t0:
                ax.fill_between([t0, t1], light["position_m"] - half, light["position_m"] + half, zorder=3,
                                label=None if drawn else "red phase", **RED_PHASE)
                drawn = True
            t += cycle


def legend_outside(ax, **kw):
    ax.legend(ncol=2, fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0, **kw)


def figures(summary, series):
    """{file name: figure} of a results folder's summary and time series."""
    vehicles = summary["vehicles"]
    t_end = max((s["t_s"][-1] for s in series if s["t_s"]), default=1.0)
    title = f"{summary['scenario']} — {summary.get('controller', '')}"
    out = {}
    for key, ylabel, name, scale in [("s_m", "position [m]", "fig_position_time.png", 1.0),
                                     ("v_mps", "speed [km/h]", "fig_speed.png", 3.6),
                                     ("a_mps2", "acceleration [m/s²]", "fig_acceleration.png", 1.0)]:
        fig, ax = plt.subplots(figsize=(12.5, 6))
        draw_vehicles(ax, vehicles, series, key, scale)
        if key == "a_mps2":
            for line in acceleration_box(ax, vehicles, series):
                print(f"fig_acceleration.png: {line}")
        if key == "s_m":
            draw_lights(ax, summary, t_end)
            ax.set_ylim(bottom=min(min(s["s_m"]) for s in series if s["s_m"]), top=summary.get("route_length_m", None))
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        legend_outside(ax, title="vehicle, role")
        fig.tight_layout()
        out[name] = fig

    fig, ax = plt.subplots(figsize=(11, 5))
    kinds = {}
    for v in vehicles:
        kind = "follower" if v["role"] == "follower" else ("heavy leader" if v["class"] == "heavy" else "leader")
        colour, hatch = LEADER_BAR[kind]
        ax.bar(v["index"], v["energy_wh"], color=colour, hatch=hatch, edgecolor="black", linewidth=0.5)
        kinds[kind] = (colour, hatch)
    ax.set_xticks([v["index"] for v in vehicles], [label(v) for v in vehicles], rotation=60, fontsize=8)
    ax.set_xlabel("vehicle, role")
    ax.set_ylabel("energy [Wh]")
    ax.set_title(f"{title}: energy per vehicle")
    ax.legend(handles=[Patch(facecolor=c, hatch=h, edgecolor="black", label=k) for k, (c, h) in kinds.items()], fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    out["fig_energy.png"] = fig
    return out


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_results.py <results dir>")
    dir_ = sys.argv[1]
    summary, series = load(dir_)
    for name, fig in figures(summary, series).items():
        try:
            fig.savefig(os.path.join(dir_, name), dpi=110)
        except OSError as e:
            fail(f"{os.path.join(dir_, name)}: {e.strerror or e}")
        plt.close(fig)
    print(f"figures: {dir_}/fig_position_time.png, fig_speed.png, fig_acceleration.png, fig_energy.png")


if __name__ == "__main__":
    main()
