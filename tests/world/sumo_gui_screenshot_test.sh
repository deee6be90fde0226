#!/usr/bin/env bash
# --sumo-gui --sumo-screenshot under a virtual X server (xvfb-run, Debian's xvfb): a short
# scenario on sumo-gui through libtraci, the view on the platoon saved at t = 15 s
# (--sumo-screenshot-at). The PNG must exist, have the size of sumo-gui's view in its window,
# not be blank (several colours) and show the platoon (its yellow vehicles). Exits 77
# (CTest SKIP_RETURN_CODE) when xvfb-run is not installed.
set -euo pipefail
GW="$1"
command -v xvfb-run > /dev/null || { echo "SKIP: xvfb-run is not installed (Debian package xvfb, tools/bootstrap)"; exit 77; }
T=$(mktemp -d)
echo "work dir $T"
trap '[[ -n "${KEEP:-}" ]] || rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
SHORT="$GREENWAVE_SOURCE_DIR/tests/bus_run/short.toml"
# A quicker variant for the GUI (it draws every step): α = 0, a 200 m route, the light at 100 m.
sed -e "s/^alpha = 10.0/alpha = 0.0/" -e "s/^position_m = 300.0 .*/position_m = 100.0/" -e "s/^length_m = 600.0 .*/length_m = 200.0/" \
  "$SHORT" > "$T/gui.toml"
# The virtual screen; sumo-gui's window is kSumoGuiWindowWidth × kSumoGuiWindowHeight
# (sumo_plant.hpp, 1280 × 720), its view that less the menus, tool bars and message pane.
SCREEN_W=1600
SCREEN_H=1200
WIN_W=1280
WIN_H=720
xvfb-run -a -s "-screen 0 ${SCREEN_W}x${SCREEN_H}x24" \
  "$GW" run --scenario "$T/gui.toml" --bus direct --plant sumo --sumo-gui --sumo-screenshot "$T/shot.png" --sumo-screenshot-at 15 \
  --out "$T/gui" --no-plots > "$T/gui.txt" 2>&1 || fail "the sumo-gui run failed: $(tail -5 "$T/gui.txt")"
[[ -s "$T/shot.png" ]] || fail "no screenshot"
/usr/bin/python3 - "$T/shot.png" "$WIN_W" "$WIN_H" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])
h, w = img.shape[:2]
W, H = int(sys.argv[2]), int(sys.argv[3])
# The view: most of the window's width, more than a third of its height.
assert 0.8 * W <= w <= W and 0.35 * H <= h <= H, f"screenshot is {w}x{h}, the window {W}x{H}"
rgb = (np.asarray(img)[..., :3] * 255).round().astype(np.uint8).reshape(-1, 3)
values, counts = np.unique(rgb, axis=0, return_counts=True)
colours = int((counts >= 10).sum())
assert colours >= 4, f"screenshot has {colours} colours of 10 pixels or more: blank"
# The view is on the platoon: its vehicles are drawn in SUMO's default yellow.
yellow = int(((rgb[:, 0] > 200) & (rgb[:, 1] > 200) & (rgb[:, 2] < 80)).sum())
assert yellow >= 50, f"only {yellow} yellow (platoon) pixels: the platoon is not in the view"
print(f"screenshot {w}x{h}, {colours} colours, {yellow} platoon pixels")
PY
echo "sumo_gui_screenshot_test: ok"
