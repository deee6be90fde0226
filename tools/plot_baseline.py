#!/usr/bin/python3
"""greenwave against the SUMO baseline: both position-time diagrams with the red phases.

Reads two results folders (summary.json and timeseries/, as tools/plot_results.py) of the same
scenario, a greenwave run and its `greenwave baseline`, and draws them side by side on the same
axes, the lights' red phases marked at each stop line, in plot_results.py's styles (one colour
and dash per vehicle, leaders marked).
Usage: /usr/bin/python3 tools/plot_baseline.py <greenwave dir> <baseline dir> <out.png>
Exit 2 on a missing or malformed folder (message names the file) or two different scenarios.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_results  # noqa: E402  (its loader and light drawing; it sets the Agg backend)
from plot_results import draw_lights, draw_vehicles, fail, load, plt  # noqa: E402


def main():
    if len(sys.argv) != 4:
        fail("usage: plot_baseline.py <greenwave dir> <baseline dir> <out.png>")
    runs = [load(d) for d in sys.argv[1:3]]
    if runs[0][0]["scenario"] != runs[1][0]["scenario"]:
        fail(f"{sys.argv[1]} is {runs[0][0]['scenario']}, {sys.argv[2]} is {runs[1][0]['scenario']}: not the same scenario")
    t_end = max(s["t_s"][-1] for _, series in runs for s in series if s["t_s"])
    s_min = min(min(s["s_m"]) for _, series in runs for s in series if s["s_m"])
    fig, axes = plt.subplots(1, 2, figsize=(16, 6), sharey=True)
    for ax, (summary, series), name in zip(axes, runs, ["greenwave", "baseline (SUMO Krauss + CACC)"]):
        draw_vehicles(ax, summary["vehicles"], series, "s_m")
        draw_lights(ax, summary, t_end)
        ax.set_xlim(0, t_end)
        ax.set_ylim(bottom=s_min, top=summary.get("route_length_m", None))
        e = sum(v["energy_wh"] for v in summary["vehicles"]) / max(1, len(summary["vehicles"]))
        stops = sum(v["stops"] for v in summary["vehicles"])
        red = sum(v["red_crossings"] for v in summary["vehicles"])
        ax.set_title(f"{summary['scenario']} — {name}\n{e:.1f} Wh/veh, {stops} stops, {red} red crossings", fontsize=10)
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("position [m]")
    # One legend for both panels: the colours and dashes are the vehicles', the roles greenwave's
    # (the baseline's are vehicle 1 leading, every other following).
    handles, labels = axes[0].get_legend_handles_labels()
    axes[1].legend(handles, labels, ncol=2, fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0,
                   title="vehicle, greenwave role", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=110)
    plt.close(fig)
    print(f"figure: {sys.argv[3]}")


if __name__ == "__main__":
    _ = plot_results
    main()
