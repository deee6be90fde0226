#!/usr/bin/python3
"""Execution-time histograms per task of a bus run's ECUs, with the task-table budget marked.

Reads RUN_DIR/ecu/*.json (greenwave-ecu --stats-json: each task's log-scale histogram
"hist_us" of all executions and "hist_clean_us" of those not preempted, buckets
[lower µs, upper µs, count]), sums the ECUs, and writes one panel per task to OUT
(default RUN_DIR/exec_histogram.png): counts per bucket on log-log axes, the two histograms
side by side in each bucket (all executions in its lower half, the not-preempted ones in its
upper half, each half of equal width on the log axis), opaque, so no bar blends into another and
the legend shows each bar's own colour; the budget as a vertical line.
Usage: plot_exec_histogram.py RUN_DIR [OUT.png]
"""
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_style import PAIR  # noqa: E402

KINDS = (("all", PAIR[1], "all (incl. preempted)"), ("clean", PAIR[0], "not preempted"))


def figure(tasks, ecus):
    """One panel per task: for each bucket [lo, hi] the two counts side by side, split at the
    bucket's geometric middle."""
    fig, axes = plt.subplots(len(tasks), 1, figsize=(8, 2.8 * len(tasks)), squeeze=False)
    for ax, (name, d) in zip(axes[:, 0], tasks.items()):
        for half, (key, colour, label) in enumerate(KINDS):
            b = sorted(d[key].items())
            if not b:
                continue
            lefts, widths, counts = [], [], []
            for lo, (hi, n) in b:
                lo_ = max(lo, 1e-3)  # a log axis has no 0: the first bucket starts at 1 ns
                mid = math.sqrt(lo_ * hi)
                left, right = (lo_, mid) if half == 0 else (mid, hi)
                lefts.append(left)
                widths.append(right - left)
                counts.append(n)
            ax.bar(lefts, counts, width=widths, align="edge", color=colour, edgecolor="black", linewidth=0.4, label=label)
        ax.axvline(d["budget"], color="black", linestyle="--", label=f"budget {d['budget']} µs")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{name}: execution time, {ecus} ECUs")
        ax.set_xlabel("execution time [µs]")
        ax.set_ylabel("executions")
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run_dir, "exec_histogram.png")
    files = sorted(glob.glob(os.path.join(run_dir, "ecu", "*.json")))
    if not files:
        print(f"plot_exec_histogram: {run_dir}/ecu: no ECU statistics (*.json)", file=sys.stderr)
        return 2
    tasks = {}  # name -> {"budget": us, "all": {lo: [hi, n]}, "clean": {...}}
    for f in files:
        try:
            with open(f) as fh:
                j = json.load(fh)
        except (OSError, ValueError) as e:
            print(f"plot_exec_histogram: {f}: {e}", file=sys.stderr)
            return 2
        for name, t in j.get("tasks", {}).items():
            d = tasks.setdefault(name, {"budget": t.get("budget_us", 0), "all": {}, "clean": {}})
            for key, src in (("all", "hist_us"), ("clean", "hist_clean_us")):
                for lo, hi, n in t.get(src, []):
                    cur = d[key].setdefault(lo, [hi, 0])
                    cur[1] += n
    fig = figure(tasks, len(files))
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
