#!/usr/bin/python3
"""Figures of a greenwave results folder, like the paper's Fig. 3-6.

Reads <dir>/summary.json and <dir>/timeseries/vehicle_NN.csv and writes
  <dir>/fig_position_time.png  position over time, red phases drawn at each light (Fig. 3/5 top)
  <dir>/fig_speed.png          speed over time (Fig. 3/5 middle)
  <dir>/fig_acceleration.png   acceleration over time (Fig. 3/5 bottom); the curves are the 10 Hz
                               samples of timeseries/, the box names the max |a| of summary.txt
                               (every control period) and any peak that falls between samples
  <dir>/fig_energy.png         energy per vehicle, leaders marked (Fig. 4/6)
Usage: /usr/bin/python3 tools/plot_results.py <results dir>
Exit 2 on a missing or malformed results folder (message names the file).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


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
    if not vehicles:
        return []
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


def label(v):
    role = "F" if v["role"] == "follower" else ("HC" if v["class"] == "heavy" else "L")
    return f"{v['index']} {role}"


def draw_lights(ax, summary, t_end):
    for light in summary.get("lights", []):
        cycle = light["green_s"] + light["red_s"]
        t = light["offset_s"] + light["green_s"] - cycle * (1 + int(light["offset_s"] // cycle))
        while t < t_end:
            ax.plot([max(t, 0), min(t + light["red_s"], t_end)], [light["position_m"]] * 2, color="red", lw=3,
                    solid_capstyle="butt")
            t += cycle


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_results.py <results dir>")
    dir_ = sys.argv[1]
    summary, series = load(dir_)
    vehicles = summary["vehicles"]
    t_end = max((s["t_s"][-1] for s in series if s["t_s"]), default=1.0)
    title = f"{summary['scenario']} — {summary.get('controller', '')}"

    for key, ylabel, name, scale in [("s_m", "position [m]", "fig_position_time.png", 1.0),
                                     ("v_mps", "speed [km/h]", "fig_speed.png", 3.6),
                                     ("a_mps2", "acceleration [m/s²]", "fig_acceleration.png", 1.0)]:
        fig, ax = plt.subplots(figsize=(11, 6))
        for v, s in zip(vehicles, series):
            leader = v["role"] == "leader"
            ax.plot(s["t_s"], [x * scale for x in s[key]], lw=1.6 if leader else 0.8, label=label(v))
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
        ax.legend(ncol=4, fontsize=7, loc="best")
        fig.tight_layout()
        fig.savefig(os.path.join(dir_, name), dpi=110)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(11, 5))
    colors = ["tab:red" if v["role"] == "leader" else "tab:blue" for v in vehicles]
    ax.bar([v["index"] for v in vehicles], [v["energy_wh"] for v in vehicles], color=colors)
    ax.set_xticks([v["index"] for v in vehicles], [label(v) for v in vehicles], rotation=60, fontsize=8)
    ax.set_ylabel("energy [Wh]")
    ax.set_title(f"{title}: energy per vehicle (red: leaders)")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(dir_, "fig_energy.png"), dpi=110)
    plt.close(fig)
    print(f"figures: {dir_}/fig_position_time.png, fig_speed.png, fig_acceleration.png, fig_energy.png")


if __name__ == "__main__":
    main()
