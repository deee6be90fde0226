#!/usr/bin/python3
"""Plots decoded CAN signals against time, from `greenwave-trace decode --format csv`
(one row per frame, one column per signal): one panel per signal (Message.Signal), one line
per channel, e.g. the Speed of every vehicle. PNG or SVG by the output's extension.
--columns names a JSON file of each column's DBC unit and value table (greenwave-trace plot
writes it): the y axis is labelled with the unit ("[-]" without one), and a signal with a value
table has its names as y ticks.
Usage: plot_signals.py DECODED.csv OUT.png|OUT.svg [--columns COLUMNS.json] [--title T]
Exit 0 drawn, 1 nothing to draw, 2 bad input or the output cannot be written (one line each).
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_style import DISTINCT_LINES, line_style  # noqa: E402


def read_series(path):
    """{column: {channel: ([t], [v])}} from the decode CSV; None if it is not one."""
    series = {}
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r, None)
        if head is None or head[:4] != ["timestamp", "channel", "id", "message"]:
            return None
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
    return series


def figure(series, columns, title=""):
    """The figure: one panel per column, one line per channel (distinct colour and dash)."""
    fig, axes = plt.subplots(len(series), 1, sharex=True, figsize=(11, 2.6 * len(series) + 0.6), squeeze=False)
    for ax, (col, by_ch) in zip(axes[:, 0], sorted(series.items())):
        for i, (ch, (ts, vs)) in enumerate(sorted(by_ch.items())):
            ax.plot(ts, vs, label=ch, linewidth=0.9, drawstyle="steps-post", **line_style(i))
        meta = columns.get(col, {})
        names = meta.get("values") or []
        if names:
            ax.set_yticks([v for v, _ in names], [f"{n} ({v:g})" for v, n in names])
            ax.set_ylabel(col)
        else:
            ax.set_ylabel(f"{col} [{meta.get('unit') or '-'}]")
        ax.grid(True, alpha=0.3)
        if len(by_ch) <= DISTINCT_LINES:
            ax.legend(fontsize="x-small", ncol=1 if len(by_ch) <= 10 else 2, loc="upper left", bbox_to_anchor=(1.005, 1.0))
    axes[-1, 0].set_xlabel("trace time [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def save(fig, out):
    """Written beside and renamed over, so a failed write leaves no half file; False on failure."""
    tmp = f"{out}.tmp{os.getpid()}"
    try:
        fig.savefig(tmp, format=out.rsplit(".", 1)[1])
        os.replace(tmp, out)
        return True
    except OSError as e:
        print(f"plot: {out}: cannot write: {e.strerror or e}", file=sys.stderr)
        try:
            os.remove(tmp)
        except OSError:
            pass
        return False


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--columns", help="JSON: {column: {unit, values: [[value, name], ...]}}")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    if not a.out.endswith((".png", ".svg")):
        print(f"plot: {a.out}: the output must end in .png or .svg", file=sys.stderr)
        return 2
    try:
        series = read_series(a.csv)
        columns = {}
        if a.columns:
            with open(a.columns) as f:
                columns = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot: cannot read the decoded signals: {e}", file=sys.stderr)
        return 2
    if series is None:
        print(f"plot: {a.csv}: not a greenwave-trace decode CSV", file=sys.stderr)
        return 2
    if not series:
        print("plot: no signal values selected (check --signal/--message/--channel)", file=sys.stderr)
        return 1
    if not save(figure(series, columns, a.title), a.out):
        return 2
    n = sum(len(v[1]) for by in series.values() for v in by.values())
    print(f"plot: {len(series)} signal(s), {n} value(s) -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
