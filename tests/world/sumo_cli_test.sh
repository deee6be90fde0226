#!/usr/bin/env bash
# greenwave run --plant sumo / traci:HOST:PORT end to end through the command line, on the
# short bus-test scenario (the paper runs on SUMO are sumo_plant_test's): a run on embedded
# libsumo, the same run against a separate `sumo` process over TraCI (it must give the same
# vehicles to the last digit), a bus run (inproc) on SUMO, and every option that does not
# apply refused with exit 2. Offline: Debian's sumo, netconvert and loopback.
set -euo pipefail
GW="$1"
T=$(mktemp -d)
SUMO_PID=""
cleanup() { [[ -n "$SUMO_PID" ]] && kill "$SUMO_PID" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

refused() {  # expected message fragment, then the arguments
  local want="$1"; shift
  set +e; out=$("$GW" run --scenario paper-I --out "$T/refused" --no-plots "$@" 2>&1); rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "exit $rc (want 2) for: $* -> $out"
  [[ "$out" == *"$want"* ]] || fail "message for: $* is '$out', want '$want'"
}
refused "--plant must be builtin, sumo or traci:HOST:PORT" --plant carla
refused "expected traci:HOST:PORT" --plant traci:localhost
refused "--sumo-cfg applies only to a SUMO plant" --sumo-cfg /dev/null
refused "does not apply to --controller baseline" --plant sumo --controller baseline
refused "--sumo-gui does not apply to --plant traci:127.0.0.1:1" --plant traci:127.0.0.1:1 --sumo-gui
refused "--sumo-cfg does not apply to --plant traci" --plant traci:127.0.0.1:1 --sumo-cfg /dev/null
refused "--sumo-screenshot needs --sumo-gui" --plant sumo --sumo-screenshot "$T/x.png"
refused "--sumo-cfg $T/none.sumocfg: no such file" --plant sumo --sumo-cfg "$T/none.sumocfg"

SHORT="$GREENWAVE_SOURCE_DIR/tests/bus_run/short.toml"
# Embedded libsumo on the generated corridor.
"$GW" run --scenario "$SHORT" --bus direct --plant sumo --out "$T/sumo" --no-plots > "$T/sumo.txt"
grep -q "plant: sumo" "$T/sumo.txt" || fail "no plant line in the run's output"
grep -q "SUMO collision reports (vehicles colliding, summed over steps): 0" "$T/sumo.txt" || fail "SUMO saw a collision on the empty corridor"
[[ -f "$T/sumo/sumo/corridor.net.xml" ]] || fail "no corridor network"

# The same run against a SUMO server over TraCI, on the network the first run generated.
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
sumo -c "$T/sumo/sumo/corridor.sumocfg" --remote-port "$PORT" --step-length 0.01 --step-method.ballistic true \
  --time-to-teleport -1 --collision.action warn --xml-validation never --no-step-log true --no-warnings true \
  > "$T/sumo_server.log" 2>&1 &
SUMO_PID=$!
"$GW" run --scenario "$SHORT" --bus direct --plant "traci:127.0.0.1:$PORT" --out "$T/traci" --no-plots > "$T/traci.txt"
wait "$SUMO_PID" || true
SUMO_PID=""
/usr/bin/python3 - "$T/sumo/summary.json" "$T/traci/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
if a["vehicles"] != b["vehicles"]:
    sys.exit("libsumo and TraCI runs differ: " + str([(x["index"], x["energy_wh"], y["energy_wh"]) for x, y in zip(a["vehicles"], b["vehicles"]) if x != y][:3]))
PY

# A bus run (the ECU nodes in this process, frames on the in-process bus) on SUMO.
"$GW" run --scenario "$SHORT" --bus inproc --plant sumo --out "$T/inproc" --no-plots > "$T/inproc.txt"
/usr/bin/python3 - "$T/inproc/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["complete"], s
for v in s["vehicles"]:
    assert v["collisions"] == 0 and v["red_crossings"] == 0, v
PY
# A vehicle that is not in the platoon: a Krauss car limited to 3 m/s, 20 m ahead of the leader
# on the generated corridor. Every ECU's radar sees whatever is ahead, the leader's too: the
# leader follows it (later at the light than on the empty road) instead of driving through it,
# and nobody touches another vehicle or crosses in red, frameless and on the bus.
mkdir -p "$T/foreign"
cp "$T/sumo/sumo/corridor.net.xml" "$T/foreign/"
/usr/bin/python3 - "$T/sumo/sumo" "$T/foreign" <<'PY'
import re, sys
start_x = float(re.search(r'id="start" x="([-0-9.]+)"', open(sys.argv[1] + "/corridor.nod.xml").read()).group(1))
edges = " ".join(re.findall(r'<edge id="([^"]+)"', open(sys.argv[1] + "/corridor.edg.xml").read()))
depart = -start_x + 20.0 + 4.5  # the car's front: 20 m of gap ahead of the leader's front at s = 0
open(sys.argv[2] + "/corridor.rou.xml", "w").write(f"""<routes>
  <vType id="slow" maxSpeed="3" length="4.5" minGap="2"/>
  <route id="platoon" edges="{edges}"/>
  <vehicle id="slow1" type="slow" route="platoon" depart="0" departPos="{depart:.1f}" departSpeed="0"/>
</routes>
""")
open(sys.argv[2] + "/corridor.sumocfg", "w").write("""<configuration>
  <input><net-file value="corridor.net.xml"/><route-files value="corridor.rou.xml"/></input>
</configuration>
""")
PY
for bus in direct inproc; do
  "$GW" run --scenario "$SHORT" --bus "$bus" --plant sumo --sumo-cfg "$T/foreign/corridor.sumocfg" --sumo-route platoon \
    --out "$T/foreign_$bus" --no-plots > "$T/foreign_$bus.txt"
  /usr/bin/python3 - "$T/sumo/summary.json" "$T/foreign_$bus/summary.json" "$bus" <<'PY'
import json, sys
empty, foreign = (json.load(open(p))["vehicles"] for p in sys.argv[1:3])
bus = sys.argv[3]
for v in foreign:
    assert v["collisions"] == 0 and v["red_crossings"] == 0, (bus, v["index"], v["collisions"], v["red_crossings"])
assert foreign[0]["light_arrival_s"][0] > empty[0]["light_arrival_s"][0] + 5.0, \
    (bus, "the leader did not slow down for the car ahead", foreign[0]["light_arrival_s"], empty[0]["light_arrival_s"])
PY
done
echo "sumo_cli_test: ok"
