#!/usr/bin/env bash
# greenwave baseline end to end through the command line on the short platoon scenario: a
# greenwave run (--bus direct), its baseline with --against (the comparison table and the
# results folder; every vehicle beyond its class's limits named in its summary.txt row), and
# bad input refused with exit 2 and the reason: greenwave run's options, an unknown option, an
# unknown scenario, an --against folder that is missing or of another scenario, an --out in
# the source tree. The acceleration figure names a max |a| its 10 Hz samples do not show.
# Offline: Debian's sumo and netconvert.
set -euo pipefail
GW="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
SHORT="$GREENWAVE_SOURCE_DIR/tests/strategy/platoon_short.toml"

refused() {  # expected message fragment, then the arguments after `greenwave baseline`
  local want="$1"; shift
  set +e; out=$("$GW" baseline "$@" 2>&1); rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "exit $rc (want 2) for: $* -> $out"
  [[ "$out" == *"$want"* ]] || fail "message for: $* is '$out', want '$want'"
}
refused "--bus applies to greenwave run, not to greenwave baseline" --scenario "$SHORT" --out "$T/r" --bus direct
refused "--plant applies to greenwave run" --scenario "$SHORT" --out "$T/r" --plant sumo
refused "--faults applies to greenwave run" --scenario "$SHORT" --out "$T/r" --faults=can.drop=0.1
refused "takes --scenario, --out, --against and --no-plots, not '--frobnicate'" --scenario "$SHORT" --out "$T/r" --frobnicate
refused "scenario error" --scenario no-such-scenario --out "$T/r"
refused "--against $T/none: $T/none/summary.json: cannot open" --scenario "$SHORT" --out "$T/r" --against "$T/none"
refused "is the source tree or one of its folders" --scenario "$SHORT" --out "$GREENWAVE_SOURCE_DIR/docs/x"

"$GW" run --scenario "$SHORT" --bus direct --out "$T/gw" --no-plots > "$T/gw.log" || fail "greenwave run: $(cat "$T/gw.log")"
refused "is a run of platoon-short, not of paper-I" --scenario paper-I --out "$T/r" --against "$T/gw"
"$GW" baseline --scenario "$SHORT" --out "$T/base" --against "$T/gw" --no-plots > "$T/base.log" 2>&1 ||
  fail "greenwave baseline: $(cat "$T/base.log")"
grep -q "SUMO collision reports (vehicles colliding, summed over steps): 0" "$T/base.log" || fail "collisions: $(cat "$T/base.log")"
grep -Eq "^all +6 \|" "$T/base.log" || fail "no comparison row for the platoon: $(cat "$T/base.log")"
grep -Eq "^light +6 \|" "$T/base.log" || fail "no comparison row for the light class: $(cat "$T/base.log")"
/usr/bin/python3 - "$T/base" <<'PY' || fail "baseline results folder"
import csv, json, sys
d = sys.argv[1]
j = json.load(open(f"{d}/summary.json"))
assert j["complete"] and j["controller"].startswith("BASELINE SUMO drivers"), j["controller"]
assert "4 s yellow" in j["controller"], j["controller"]
assert len(j["vehicles"]) == 6
rows = {int(l[:3]): l for l in open(f"{d}/summary.txt") if l[:3].strip().isdigit()}
noted = 0
for v in j["vehicles"]:
    assert v["finished"] and v["collisions"] == 0 and v["energy_wh"] > 0, v
    assert v["red_crossings"] == 0, v
    if v["max_abs_accel_mps2"] > 4.0 + 1e-3:  # the light class's accel_max and -accel_min
        assert v["note"].startswith("SUMO emergency braking beyond the class's 4.00 m/s²"), v
        assert rows[v["index"]].rstrip("\n").endswith(" " + v["note"]), rows[v["index"]]
        noted += 1
    else:
        assert v["note"] == "", v
    series = list(csv.DictReader(open(f"{d}/timeseries/vehicle_{v['index']:02d}.csv")))
    assert float(series[-1]["s_m"]) >= j["route_length_m"], (v["index"], series[-1])
assert noted > 0, "the short scenario's followers brake beyond 4 m/s² behind the stopped leader"
for f in ["summary.txt", "sumo/corridor.net.xml", "sumo/baseline.types.xml"]:
    open(f"{d}/{f}").close()
PY
# Both position-time diagrams with the red phases, and the figure script's own refusals.
/usr/bin/python3 "$GREENWAVE_SOURCE_DIR/tools/plot_baseline.py" "$T/gw" "$T/base" "$T/fig.png" > /dev/null ||
  fail "plot_baseline.py"
[[ -s "$T/fig.png" ]] || fail "no figure written"
set +e; out=$(/usr/bin/python3 "$GREENWAVE_SOURCE_DIR/tools/plot_baseline.py" "$T/gw" "$T/none" "$T/x.png" 2>&1); rc=$?; set -e
[[ $rc -eq 2 && "$out" == *"$T/none/summary.json"* ]] || fail "plot_baseline.py on a missing folder: exit $rc, '$out'"
# A max |a| between the 10 Hz samples (a one-step speed jump) is named in the figure and on stdout.
/usr/bin/python3 - "$T/peak" <<'PY' || fail "writing the peak folder"
import json, os, sys
d = sys.argv[1]
os.makedirs(f"{d}/timeseries")
v = {"index": 1, "class": "light", "role": "leader", "energy_wh": 1.0, "max_abs_accel_mps2": 1192.52,
     "note": "SUMO emergency stop at 72.39 s"}
json.dump({"scenario": "x", "controller": "y", "vehicles": [v, dict(v, index=2, max_abs_accel_mps2=9.2, note="")],
           "lights": [], "route_length_m": 10}, open(f"{d}/summary.json", "w"))
for i in (1, 2):
    with open(f"{d}/timeseries/vehicle_0{i}.csv", "w") as f:
        f.write("t_s,s_m,v_mps,a_mps2\n0.0,0,10,0\n0.1,1,9.1,-9.0\n0.2,2,9,0\n")
PY
out=$(/usr/bin/python3 "$GREENWAVE_SOURCE_DIR/tools/plot_results.py" "$T/peak") || fail "plot_results.py: $out"
[[ "$out" == *"fig_acceleration.png: vehicle 1: 1192.52 m/s² between the samples (largest sample 9.00) — SUMO emergency stop at 72.39 s"* ]] ||
  fail "the figure does not name vehicle 1's peak: $out"
[[ "$out" != *"vehicle 2:"* ]] || fail "vehicle 2's peak is 0.2 m/s² above its samples, not a hidden one: $out"
echo "sumo_baseline_cli_test: OK"
