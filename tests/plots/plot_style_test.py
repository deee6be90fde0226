#!/usr/bin/python3
"""The figures as a controls engineer reads them, checked on their matplotlib objects (not
pixels): every one of 20 vehicles (or channels) has its own line style, the colours are
colour-blind safe (tools/plot_style.py, Okabe-Ito), leaders are marked by a marker and not only
by line width, red phases are hatched bands, the histogram's two kinds of bar do not overlap (no
blending) and match their legend, and every axis carries its unit.
Usage: plot_style_test.py TOOLS_DIR
"""
import json
import os
import sys
import tempfile
import unittest

TOOLS = os.path.abspath(sys.argv.pop(1))
sys.path.insert(0, TOOLS)
sys.path.insert(0, os.path.join(TOOLS, "trace"))
sys.path.insert(0, os.path.join(TOOLS, "campaign"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402

import campaign_report  # noqa: E402
import plot_exec_histogram  # noqa: E402
import plot_results  # noqa: E402
import plot_signals  # noqa: E402
from plot_style import OKABE_ITO  # noqa: E402

SAFE = {c.lower() for c in OKABE_ITO.values()}
NOT_SAFE = {to_hex(c) for c in ("red", "green", "tab:red", "tab:green", "lime")}


def hexes(colours):
    return {to_hex(c) for c in colours}


def platoon(n=20, leaders=None):
    """A summary and 10 Hz series like a paper-II run: leaders 1, 13 (Condition 1), 16 (the
    heavy vehicle, Condition 2)."""
    leaders = leaders or {1: "initial", 13: "condition1", 16: "condition2"}
    vehicles, series = [], []
    for i in range(1, n + 1):
        lead = i in leaders
        vehicles.append({"index": i, "class": "heavy" if i == 16 else "light", "role": "leader" if lead else "follower",
                         "reason": leaders.get(i, "none"), "follows": 0 if lead else i - 1, "energy_wh": 100.0 + i,
                         "stops": 0, "red_crossings": 0})
        t = [k / 10 for k in range(0, 3000)]
        series.append({"t_s": t, "s_m": [-8.0 * i + 2.0 * x for x in t], "v_mps": [min(12.0, x) for x in t],
                       "a_mps2": [1.0 if x < 12 else 0.0 for x in t]})
    summary = {"scenario": "paper-II", "controller": "Eco-CACC", "route_length_m": 600.0, "vehicles": vehicles,
               "lights": [{"position_m": 200.0, "green_s": 30.0, "red_s": 30.0, "offset_s": 0.0},
                          {"position_m": 450.0, "green_s": 40.0, "red_s": 20.0, "offset_s": 10.0}]}
    return summary, series


def vehicle_lines(ax, n):
    lines = [l for l in ax.get_lines() if not l.get_label().startswith("_")]
    assert len(lines) == n, [l.get_label() for l in ax.get_lines()]
    return lines


class ResultFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.summary, cls.series = platoon()
        cls.figs = plot_results.figures(cls.summary, cls.series)

    def test_twenty_vehicles_have_twenty_distinct_colour_blind_safe_styles(self):
        for name in ("fig_position_time.png", "fig_speed.png", "fig_acceleration.png"):
            ax = self.figs[name].axes[0]
            lines = vehicle_lines(ax, 20)
            styles = [(to_hex(l.get_color()), l.get_linestyle()) for l in lines]
            self.assertEqual(len(set(styles)), 20, f"{name}: {styles}")
            self.assertLessEqual(hexes(l.get_color() for l in lines), SAFE, name)
            # Neighbours in the platoon (whose lines lie side by side) differ in colour.
            for a, b in zip(lines, lines[1:]):
                self.assertNotEqual(to_hex(a.get_color()), to_hex(b.get_color()), (a.get_label(), b.get_label()))

    def test_leaders_carry_a_marker_followers_none(self):
        ax = self.figs["fig_speed.png"].axes[0]
        for v, line in zip(self.summary["vehicles"], vehicle_lines(ax, 20)):
            if v["role"] == "leader":
                self.assertIn(line.get_marker(), ("o", "^", "s"), line.get_label())
            else:
                self.assertIn(line.get_marker(), ("None", "", None), line.get_label())
        markers = {l.get_label(): l.get_marker() for l in vehicle_lines(ax, 20)}
        self.assertEqual(markers["1 L"], "o")
        self.assertEqual(markers["13 L C1"], "^")
        self.assertEqual(markers["16 HC C2"], "s")

    def test_red_phases_are_hatched_bands_not_red_on_green(self):
        ax = self.figs["fig_position_time.png"].axes[0]
        bands = [c for c in ax.collections if c.get_hatch()]
        # Up to t_end = 299.9 s. Light 1 (green 30 s from offset 0, then red 30 s): red from 30 s
        # every 60 s, 5 phases. Light 2 (offset 10 s, green 40 s, red 20 s): red until 10 s (the
        # phase before its offset), then from 50 s every 60 s, the last cut at the end: 6.
        self.assertEqual(len(bands), 11)
        for c in bands:
            self.assertEqual(c.get_hatch(), "////")
            self.assertEqual(to_hex(c.get_facecolor()[0]), OKABE_ITO["vermillion"].lower())
        self.assertIn("red phase", [t.get_text() for t in ax.get_legend().get_texts()])
        for fig in self.figs.values():
            for a in fig.axes:
                used = hexes(l.get_color() for l in a.get_lines()) | hexes(p.get_facecolor() for p in a.patches)
                self.assertFalse(used & NOT_SAFE, used & NOT_SAFE)

    def test_energy_bars_mark_leaders_by_hatch(self):
        ax = self.figs["fig_energy.png"].axes[0]
        bars = ax.patches
        self.assertEqual(len(bars), 20)
        for v, bar in zip(self.summary["vehicles"], bars):
            self.assertEqual(bool(bar.get_hatch()), v["role"] == "leader", v["index"])
        self.assertEqual([t.get_text() for t in ax.get_legend().get_texts()], ["leader", "follower", "heavy leader"])

    def test_every_axis_has_its_unit(self):
        want = {"fig_position_time.png": "position [m]", "fig_speed.png": "speed [km/h]",
                "fig_acceleration.png": "acceleration [m/s²]", "fig_energy.png": "energy [Wh]"}
        for name, ylabel in want.items():
            ax = self.figs[name].axes[0]
            self.assertEqual(ax.get_ylabel(), ylabel)
            if name != "fig_energy.png":
                self.assertEqual(ax.get_xlabel(), "time [s]")


class ExecHistogram(unittest.TestCase):
    def test_two_histograms_side_by_side_opaque_and_as_their_legend(self):
        tasks = {"control": {"budget": 400, "all": {1.0: [2.0, 50], 2.0: [4.0, 30], 4.0: [8.0, 5]},
                             "clean": {1.0: [2.0, 45], 2.0: [4.0, 20]}}}
        fig = plot_exec_histogram.figure(tasks, 5)
        ax = fig.axes[0]
        bars = {}
        for container in ax.containers:
            bars[container.get_label()] = list(container)
        all_, clean = bars["all (incl. preempted)"], bars["not preempted"]
        self.assertEqual((len(all_), len(clean)), (3, 2))
        for a, c in zip(all_, clean):  # same bucket: [lo, mid] and [mid, hi], no overlap
            self.assertLessEqual(a.get_x() + a.get_width(), c.get_x() + 1e-12)
            self.assertAlmostEqual((a.get_x() + a.get_width()) ** 2, a.get_x() * (c.get_x() + c.get_width()))
        for b in all_ + clean:
            self.assertIn(b.get_alpha(), (None, 1.0))
        handles = {t.get_text(): h for t, h in zip(ax.get_legend().get_texts(), ax.get_legend().legend_handles
                                                    if hasattr(ax.get_legend(), "legend_handles")
                                                    else ax.get_legend().legendHandles)}
        self.assertEqual(to_hex(handles["all (incl. preempted)"].get_facecolor()), to_hex(all_[0].get_facecolor()))
        self.assertEqual(to_hex(handles["not preempted"].get_facecolor()), to_hex(clean[0].get_facecolor()))
        self.assertNotEqual(to_hex(all_[0].get_facecolor()), to_hex(clean[0].get_facecolor()))
        self.assertLessEqual(hexes([all_[0].get_facecolor(), clean[0].get_facecolor()]), SAFE)
        self.assertEqual(ax.get_xlabel(), "execution time [µs]")


class TracePlot(unittest.TestCase):
    def test_units_value_names_and_twenty_channels(self):
        t = [k * 0.01 for k in range(50)]
        series = {"VehicleState.Speed": {f"gw{i:02d}": (t, [float(i)] * 50) for i in range(1, 21)},
                  "SpatLight0.Phase": {"gw01": (t, [0.0, 1.0] * 25)},
                  "EcuStatus.CpuLoad": {"gw01": (t, [1.0] * 50)}}
        columns = {"VehicleState.Speed": {"unit": "m/s", "values": []},
                   "SpatLight0.Phase": {"unit": "", "values": [[0, "Red"], [1, "Green"], [2, "Yellow"], [3, "Dark"]]},
                   "EcuStatus.CpuLoad": {"unit": "", "values": []}}
        fig = plot_signals.figure(series, columns)
        axes = {a.get_ylabel(): a for a in fig.axes}
        self.assertIn("VehicleState.Speed [m/s]", axes)
        self.assertIn("EcuStatus.CpuLoad [-]", axes)
        phase = axes["SpatLight0.Phase"]
        self.assertEqual([t.get_text() for t in phase.get_yticklabels()], ["Red (0)", "Green (1)", "Yellow (2)", "Dark (3)"])
        lines = axes["VehicleState.Speed [m/s]"].get_lines()
        self.assertEqual(len({(to_hex(l.get_color()), l.get_linestyle()) for l in lines}), 20)
        self.assertLessEqual(hexes(l.get_color() for l in lines), SAFE)
        self.assertEqual(fig.axes[-1].get_xlabel(), "trace time [s]")

    def test_an_unwritable_output_is_one_line_and_exit_2(self):
        d = tempfile.mkdtemp()
        csv = os.path.join(d, "s.csv")
        with open(csv, "w") as f:
            f.write("timestamp,channel,id,message,VehicleState.Speed,data\n0.0,gw01,0x100,VehicleState,1.5,00\n")
        cols = os.path.join(d, "c.json")
        with open(cols, "w") as f:
            json.dump({"VehicleState.Speed": {"unit": "m/s", "values": []}}, f)
        import subprocess
        p = subprocess.run([sys.executable, os.path.join(TOOLS, "trace", "plot_signals.py"), csv, "/proc/x.png", "--columns", cols],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn("plot: /proc/x.png: cannot write:", p.stderr)


class CampaignFigures(unittest.TestCase):
    def test_safe_and_unsafe_differ_in_shape_and_colour_blind_safe_colour(self):
        rows = [{"status": "ok", "collisions": "0", "red_crossings": "0", "min_gap_m": "3.0", "fault:v2v.loss": "0.1"},
                {"status": "ok", "collisions": "1", "red_crossings": "0", "min_gap_m": "-0.5", "fault:v2v.loss": "0.6"}]
        figs = campaign_report.figure_objects(rows, [], plt)
        ax = figs["fig_min_gap_vs_v2v.png"].axes[0]
        safe, unsafe = ax.collections[:2]
        self.assertNotEqual(safe.get_paths()[0].vertices.tolist(), unsafe.get_paths()[0].vertices.tolist())
        self.assertLessEqual(hexes([safe.get_facecolor()[0], unsafe.get_facecolor()[0]]), SAFE)
        self.assertEqual(ax.get_ylabel(), "min bumper gap in the platoon [m]")


if __name__ == "__main__":
    unittest.main(verbosity=2)
