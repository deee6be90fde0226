#!/usr/bin/python3
"""Plots decoded CAN signals against time, from `greenwave-trace decode --format csv`
(one row per frame, one column per signal): one panel per signal (Message.Signal), one line
per channel, e.g. the Speed of every vehicle. PNG or SVG by the output's extension.
Usage: plot_signals.py DECODED.csv OUT.png|OUT.svg [--title T]
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    if not a.out.endswith((".png", ".svg")):
        print(f"plot: {a.out}: the output must end in .png or .svg", file=sys.stderr)
        return 2
    series = {}  # column -> channel -> ([t], [v])
    with open(a.csv, newline="") as f:
        r = csv.reader(f)
        head = next(r, None)
        if head is None or head[:4] != ["timestamp", "channel", "id", "message"]:
            print(f"plot: {a.csv}: not a greenwave-trace decode CSV", file=sys.stderr)
            return 2
        cols = head[4:-1]
        for row in r:
            if len(row) != len(head):
                continue
            t = float(row[0])
            for i, c in enumerate(cols):
                v = row[4 + i]
                if v != "":
                    ts, vs = series.setdefault(c, {}).setdefault(row[1], ([], []))
                    ts.append(t)
                    vs.append(float(v))
    if not series:
        print("plot: no signal values selected (check --signal/--message/--channel)", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(len(series), 1, sharex=True, figsize=(10, 2.6 * len(series) + 0.6), squeeze=False)
    for ax, (col, by_ch) in zip(axes[:, 0], sorted(series.items())):
        for ch, (ts, vs) in sorted(by_ch.items()):
            ax.plot(ts, vs, label=ch, linewidth=0.9, drawstyle="steps-post")
        ax.set_ylabel(col)
        ax.grid(True, alpha=0.3)
        if len(by_ch) <= 20:
            ax.legend(fontsize="x-small", ncol=min(len(by_ch), 10), loc="upper right")
    axes[-1, 0].set_xlabel("trace time [s]")
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out)
    n = sum(len(v[1]) for by in series.values() for v in by.values())
    print(f"plot: {len(series)} signal(s), {n} value(s) -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
