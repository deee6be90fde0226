#!/usr/bin/python3
"""Plot |Γ(jω)| (string stability of the PID-CACC) from the CSV written by
`greenwave stability --csv FILE` (sim_host/analysis/stability_report.hpp, write_gamma_csv).

CSV columns: label,kp,kd,ka,h_s,tau_s,delay_s,mode,omega_radps,gamma_abs — one curve per
label; several files may be given. ‖Γ‖∞ ≤ 1 (the dotted line) means string stable.

Usage: /usr/bin/python3 tools/plot_stability.py gamma.csv [more.csv ...] -o gamma.png
"""
import argparse
import csv
import os
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt  # noqa: E402
from plot_style import line_style  # noqa: E402


def read_curves(paths):
    curves = OrderedDict()
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                key = row["label"]
                if len(paths) > 1:
                    key = f"{key} ({path})"
                if key not in curves:
                    curves[key] = {"meta": row, "w": [], "g": []}
                curves[key]["w"].append(float(row["omega_radps"]))
                curves[key]["g"].append(float(row["gamma_abs"]))
    return curves


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+", help="CSV file(s) from greenwave stability")
    ap.add_argument("-o", "--output", required=True, help="PNG (or SVG) to write")
    ap.add_argument("--title", default="String stability of the PID-CACC: |Γ(jω)| = |a_i / a_{i−1}|")
    ap.add_argument("--wmin", type=float, default=1e-3, help="left end of the ω axis [rad/s]")
    args = ap.parse_args(argv)

    curves = read_curves(args.csv)
    if not curves:
        print("plot_stability: no data rows", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for i, (label, c) in enumerate(curves.items()):
        m = c["meta"]
        peak = max(c["g"])
        w_peak = c["w"][c["g"].index(peak)]
        legend = (f"{label}: K=[{m['kp']} {m['kd']} {m['ka']}], h={m['h_s']} s, "
                  f"θ={m['delay_s']} s, ‖Γ‖∞={peak:.4f} @ {w_peak:.3g} rad/s")
        pts = [(w, g) for w, g in zip(c["w"], c["g"]) if w >= args.wmin]
        ax.semilogx([p[0] for p in pts], [p[1] for p in pts], label=legend, **line_style(i))
    ax.axhline(1.0, color="k", linestyle=":", linewidth=0.8)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("|Γ(jω)|")
    ax.set_title(args.title, fontsize=10)
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output} ({len(curves)} curves)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
