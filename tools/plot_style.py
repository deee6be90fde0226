"""Colours and line styles of greenwave's figures (tools/plot_results.py, plot_baseline.py,
plot_exec_histogram.py, plot_stability.py, trace/plot_signals.py, campaign/campaign_report.py).

Colour-blind safe: the eight colours of Okabe & Ito, "Color Universal Design" (2008), which stay
distinct under protanopia, deuteranopia and tritanopia. Yellow is kept out of lines (too light
on white). Seven colours times three dash patterns give 21 distinct line styles, so the 20
vehicles of the paper's platoon (or 20 channels) never share one; neighbours in the platoon
differ in colour. Nothing is told apart by red against green: a red phase is a hatched band, a
leader a marker, a safe run a shape.
"""

OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
LINE_COLOURS = [OKABE_ITO[c] for c in ("blue", "orange", "bluish_green", "reddish_purple", "sky_blue", "vermillion",
                                       "black")]
DASHES = ["-", "--", "-."]
DISTINCT_LINES = len(LINE_COLOURS) * len(DASHES)

# A traffic light's red phase on a position-time diagram: a hatched vermillion band, black edged.
RED_PHASE = {"facecolor": OKABE_ITO["vermillion"], "edgecolor": "black", "hatch": "////", "linewidth": 0.6}
# Leaders: a marker on their line (and a hatched bar in the energy figure).
LEADER_MARKER = {"initial": "o", "condition1": "^", "condition2": "s"}
LEADER_BAR = {"follower": (OKABE_ITO["blue"], ""), "leader": (OKABE_ITO["orange"], "//"),
              "heavy leader": (OKABE_ITO["vermillion"], "xx")}
# Two kinds of one measurement side by side (histograms) or an outcome (safe / not safe): colour
# and a second cue (position, marker shape), never colour alone.
PAIR = (OKABE_ITO["blue"], OKABE_ITO["orange"])
OUTCOME = {True: (OKABE_ITO["blue"], "o"), False: (OKABE_ITO["vermillion"], "X")}


def line_style(i):
    """The i-th (0-based) of DISTINCT_LINES distinct (colour, dash) pairs: colour changes first."""
    return {"color": LINE_COLOURS[i % len(LINE_COLOURS)], "linestyle": DASHES[(i // len(LINE_COLOURS)) % len(DASHES)]}
