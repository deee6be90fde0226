#!/usr/bin/env bash
# Background traffic on SUMO's generated corridor ([traffic], docs/sumo.md "Background
# traffic"), one kind per invocation, on the short bus-test scenario with the [traffic] table
# appended: the run must have no collision (World: platoon gaps; plant: radar contacts with a
# non-platoon vehicle) and no red crossing, and the traffic must really have happened.
#   side_streets  side-street vehicles queued and crossed in the main road's red only, and the
#                 platoon's run is the empty corridor's to the last digit (SPaT unchanged)
#   slow_vehicle  the leader follows a 10 km/h car: it passes the light more than 10 s later
#                 than on the empty road (frameless and on the in-process bus)
#   cut_in        the cut-in car was in the platoon's lane between members 2 and 3, member 3's
#                 radar saw it and its ECU followed it in ACC (a faster variant of the
#                 scenario, roomy(); frameless and on the in-process bus)
#   paper_cut_in  paper-II with a cut-in: ACC behind the car, a leader switch at light 1 and
#                 nobody stopping twice
#   refused       [traffic] with a plant or option it does not apply to, and bad values: exit 2
# Offline: Debian's sumo and netconvert.
set -euo pipefail
GW="$1"
KIND="$2"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL ($KIND): $*" >&2; exit 1; }
SHORT="$GREENWAVE_SOURCE_DIR/tests/bus_run/short.toml"

scenario() {  # file, then the [traffic] lines
  local f="$1"; shift
  { cat "$SHORT"; echo; printf '%s\n' "$@"; } > "$f"
}
# The short scenario's planner keeps the platoon at 4.75 m/s, 5.3 m apart: no room for a car.
# The cut-in test's variant drives faster (α = 0, one long green) with a 1 s time gap, so the
# gap between members 2 and 3 is 9.3 m, room for a 4.5 m car that SUMO's lane changer accepts.
roomy() {  # file
  sed -i -e 's/^alpha = 10.0/alpha = 0.0/' -e 's/^green_s = 40.0 .*/green_s = 100.0/' -e 's/^headway_s = 0.7/headway_s = 1.0/' "$1"
  grep -q '^headway_s = 1.0' "$1" && grep -q '^green_s = 100.0' "$1" && grep -q '^alpha = 0.0' "$1" || fail "short.toml changed: update roomy()"
}

run() {  # name, scenario, extra options
  local name="$1" sc="$2"; shift 2
  "$GW" run --scenario "$sc" --plant sumo --out "$T/$name" --no-plots "$@" > "$T/$name.txt" 2>&1 ||
    fail "run $name failed: $(tail -5 "$T/$name.txt")"
}

safe() {  # summary.json: every vehicle finished, no collision, no red crossing; no radar contact
  /usr/bin/python3 - "$1/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["complete"], "incomplete run"
for v in s["vehicles"]:
    assert v["finished"], ("vehicle did not finish", v["index"])
    assert v["collisions"] == 0, ("collision", v["index"], v["collisions"])
    assert v["red_crossings"] == 0, ("red crossing", v["index"], v["red_crossings"])
PY
  if grep -q "contacts [1-9]" "$1.txt"; then fail "a platoon vehicle touched a non-platoon vehicle: $(grep contacts "$1.txt")"; fi
}

case "$KIND" in
side_streets)
  scenario "$T/side.toml" "[traffic.side_streets]" "flow_veh_per_h = 900"
  run empty "$SHORT" --bus direct
  run side "$T/side.toml" --bus direct
  safe "$T/side"
  line=$(grep "traffic side_streets:" "$T/side.txt") || fail "no side-street report"
  [[ "$line" =~ crossed\ ([0-9]+),\ crossed\ in\ the\ main\ road\'s\ green\ ([0-9]+),\ longest\ queue\ per\ light\ ([0-9]+) ]] ||
    fail "unreadable report: $line"
  (( BASH_REMATCH[1] >= 5 )) || fail "only ${BASH_REMATCH[1]} side-street vehicles crossed: $line"
  (( BASH_REMATCH[2] == 0 )) || fail "side-street vehicles crossed in the main road's green: $line"
  (( BASH_REMATCH[3] >= 3 )) || fail "no queue at the light: $line"
  grep -q "linkIndex=\"2\"" "$T/side/sumo/corridor.tll.xml" || fail "no cross-street signal group"
  # The cross street never reaches the platoon's lane, and the main road's SPaT is unchanged:
  # the platoon drives exactly as on the empty corridor.
  /usr/bin/python3 - "$T/empty/summary.json" "$T/side/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["vehicles"] for p in sys.argv[1:3])
assert a == b, "the platoon differs from the empty corridor's run"
PY
  ;;
slow_vehicle)
  scenario "$T/slow.toml" "[traffic.slow_vehicle]" "speed_kmh = 10.0" "gap_m = 20.0"
  # 600 m at 10 km/h take 216 s: a time budget the platoon can finish in behind the car.
  sed -i 's/^t_max_s = 200.0 .*/t_max_s = 400.0/' "$T/slow.toml"
  grep -q '^t_max_s = 400.0' "$T/slow.toml" || fail "short.toml changed: update the t_max_s edit"
  run empty "$SHORT" --bus direct
  for bus in direct inproc; do
    run "slow_$bus" "$T/slow.toml" --bus "$bus"
    safe "$T/slow_$bus"
    grep -q "traffic radar vehicle 1: behind a non-platoon vehicle" "$T/slow_$bus.txt" || fail "the leader's radar never saw the slow car ($bus)"
    /usr/bin/python3 - "$T/empty/summary.json" "$T/slow_$bus/summary.json" "$bus" <<'PY'
import json, sys
empty, slow = (json.load(open(p))["vehicles"] for p in sys.argv[1:3])
assert slow[0]["light_arrival_s"][0] > empty[0]["light_arrival_s"][0] + 10.0, \
    (sys.argv[3], "the leader did not slow down behind the slow car", slow[0]["light_arrival_s"], empty[0]["light_arrival_s"])
PY
  done
  ;;
cut_in)
  scenario "$T/cut.toml" "[traffic.cut_in]" "after_vehicle = 2" "time_s = 15.0"
  roomy "$T/cut.toml"
  for bus in direct inproc; do
    run "cut_$bus" "$T/cut.toml" --bus "$bus"
    safe "$T/cut_$bus"
    grep -q "traffic cut_in: in lane 0 at t = 15.0[0-9] s between vehicles 2 and 3" "$T/cut_$bus.txt" ||
      fail "no cut-in between vehicles 2 and 3 ($bus): $(grep 'traffic cut_in' "$T/cut_$bus.txt")"
    grep -q "traffic radar vehicle 3: behind a non-platoon vehicle" "$T/cut_$bus.txt" || fail "vehicle 3's radar never saw the cut-in car ($bus)"
  done
  # Vehicle 3 sees another vehicle than its beacon's sender: it follows it in ACC mode (no
  # feed-forward), for most of the ~75 s the cut-in car stays ahead of it; the others do not.
  acc=$(sed -n 's/^traffic ecu vehicle 3: ACC \([0-9.]*\) s.*/\1/p' "$T/cut_direct.txt")
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$acc') > 50.0 else 1)" || fail "vehicle 3 in ACC for only ${acc:-?} s behind the cut-in car"
  other=$(sed -n 's/^traffic ecu vehicle 4: ACC \([0-9.]*\) s.*/\1/p' "$T/cut_direct.txt")
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$other') < 1.0 else 1)" || fail "vehicle 4 in ACC for ${other:-?} s"
  grep -q 'numLanes="2"' "$T/cut_direct/sumo/corridor.edg.xml" || fail "the corridor has one lane"
  ;;
paper_cut_in)
  # paper-II with a cut-in between 5 and 6 at 40 s: vehicle 6 follows the car in ACC; the
  # string behind falls back and one of its vehicles, stopped at light 1's red, becomes a leader
  # there (Condition 1 at run time) and passes light 2 in its next green on the plan it makes
  # from the line: no vehicle stops twice (the frameless run advances a DP started mid-run).
  PAPER="$GREENWAVE_SOURCE_DIR/sim_host/scenarios/paper-II.toml"
  cp "$GREENWAVE_SOURCE_DIR/sim_host/scenarios/paper-II.keys" "$T/"
  { cat "$PAPER"; echo; printf '%s\n' "[traffic.cut_in]" "after_vehicle = 5" "time_s = 40.0"; } > "$T/paper-cut.toml"
  run paper_cut "$T/paper-cut.toml" --bus direct
  safe "$T/paper_cut"
  grep -q "traffic cut_in: in lane 0 at t = 40.0[0-9] s between vehicles 5 and 6" "$T/paper_cut.txt" || fail "no cut-in between 5 and 6"
  acc=$(sed -n 's/^traffic ecu vehicle 6: ACC \([0-9.]*\) s.*/\1/p' "$T/paper_cut.txt")
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$acc') > 300.0 else 1)" || fail "vehicle 6 in ACC for only ${acc:-?} s"
  grep -q "leader switches 1" "$T/paper_cut.txt" || fail "no leader switch at run time: $(grep 'leader switches' "$T/paper_cut.txt" | head -3)"
  /usr/bin/python3 - "$T/paper_cut/summary.json" <<'PY'
import json, sys
for v in json.load(open(sys.argv[1]))["vehicles"]:
    assert v["stops"] <= 1, ("vehicle stopped twice", v["index"], v["stops"], v["light_arrival_s"])
PY
  ;;
refused)
  scenario "$T/side.toml" "[traffic.side_streets]"
  refused() {  # expected message fragment, scenario, then the arguments
    local want="$1" sc="$2"; shift 2
    set +e; out=$("$GW" run --scenario "$sc" --out "$T/refused" --no-plots --bus direct "$@" 2>&1); rc=$?; set -e
    [[ $rc -eq 2 ]] || fail "exit $rc (want 2) for: $sc $* -> $out"
    [[ "$out" == *"$want"* ]] || fail "message for: $sc $* is '$out', want '$want'"
  }
  refused "[traffic] (vehicles outside the platoon, on SUMO's generated corridor) needs --plant sumo" "$T/side.toml"
  refused "does not apply to --plant traci:127.0.0.1:1" "$T/side.toml" --plant traci:127.0.0.1:1
  refused "does not apply to --sumo-cfg" "$T/side.toml" --plant sumo --sumo-cfg "$T/side.toml"
  refused "does not apply to --controller baseline" "$T/side.toml" --controller baseline
  scenario "$T/bad1.toml" "[traffic.side_streets]" "flow_veh_per_h = -5"
  refused "bad1.toml" "$T/bad1.toml" --plant sumo
  refused "traffic.side_streets.flow_veh_per_h" "$T/bad1.toml" --plant sumo
  scenario "$T/bad2.toml" "[traffic.cut_in]" "after_vehicle = 5"
  refused "traffic.cut_in.after_vehicle: must be an integer in [1, 4]" "$T/bad2.toml" --plant sumo
  scenario "$T/bad3.toml" "[traffic.slow_vehicle]" "speed_kmh = 70"
  refused "traffic.slow_vehicle.speed_kmh" "$T/bad3.toml" --plant sumo
  scenario "$T/bad4.toml" "[traffic.side_streets]" "yellow_s = 20" "all_red_s = 15"
  refused "leaves the cross street no green" "$T/bad4.toml" --plant sumo
  scenario "$T/bad5.toml" "[traffic.cut_in]" "after_vehicle = 1" "lane = 2"
  refused "lane" "$T/bad5.toml" --plant sumo
  scenario "$T/bad6.toml" "[traffic.side_street]"
  refused "side_street" "$T/bad6.toml" --plant sumo
  set +e; out=$("$GW" baseline --scenario "$T/side.toml" --out "$T/bl" --no-plots 2>&1); rc=$?; set -e
  [[ $rc -eq 2 && "$out" == *"[traffic] applies to greenwave run --plant sumo"* ]] || fail "baseline with [traffic]: exit $rc, $out"
  ;;
*) fail "unknown kind" ;;
esac
echo "sumo_traffic_test $KIND: ok"
