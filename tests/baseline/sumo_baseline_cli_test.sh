#!/usr/bin/env bash
# greenwave baseline end to end through the command line on the short platoon scenario: a
# greenwave run (--bus direct), its baseline with --against (the comparison table and the
# results folder), and bad input refused with exit 2 and the reason: greenwave run's options,
# an unknown option, an unknown scenario, an --against folder that is missing or of another
# scenario, an --out in the source tree. Offline: Debian's sumo and netconvert.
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
assert len(j["vehicles"]) == 6
for v in j["vehicles"]:
    assert v["finished"] and v["collisions"] == 0 and v["energy_wh"] > 0, v
    rows = list(csv.DictReader(open(f"{d}/timeseries/vehicle_{v['index']:02d}.csv")))
    assert float(rows[-1]["s_m"]) >= j["route_length_m"], (v["index"], rows[-1])
for f in ["summary.txt", "sumo/corridor.net.xml", "sumo/baseline.types.xml"]:
    open(f"{d}/{f}").close()
PY
# Both position-time diagrams with the red phases, and the figure script's own refusals.
/usr/bin/python3 "$GREENWAVE_SOURCE_DIR/tools/plot_baseline.py" "$T/gw" "$T/base" "$T/fig.png" > /dev/null ||
  fail "plot_baseline.py"
[[ -s "$T/fig.png" ]] || fail "no figure written"
set +e; out=$(/usr/bin/python3 "$GREENWAVE_SOURCE_DIR/tools/plot_baseline.py" "$T/gw" "$T/none" "$T/x.png" 2>&1); rc=$?; set -e
[[ $rc -eq 2 && "$out" == *"$T/none/summary.json"* ]] || fail "plot_baseline.py on a missing folder: exit $rc, '$out'"
echo "sumo_baseline_cli_test: OK"
