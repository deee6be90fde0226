"""greenwave-ecu: bad arguments / scenario / bus exit 2 with a clear message; --help exits 0;
a silent host ends a lockstep ECU with exit 3 after printing the RAM report and the stats line.
Usage: ecu_args_test.py <greenwave-ecu> <short_route.toml>"""
import subprocess
import sys

exe, scen = sys.argv[1], sys.argv[2]
failures = []


def run(args, code, needle, stream="stderr", timeout=30):
    p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=timeout)
    text = p.stderr if stream == "stderr" else p.stdout
    if p.returncode != code or needle not in text:
        failures.append(f"{args}: rc {p.returncode} (want {code}), {stream} lacks {needle!r}:\n"
                        f"stdout: {p.stdout}\nstderr: {p.stderr}")
    return p


run([], 2, "required")
run(["--scenario", scen, "--node", "0", "--bus", "inproc:gw01"], 2, "--node")
run(["--scenario", scen, "--node", "1", "--bus", "inproc:gw01", "--clock", "sometimes"], 2, "--clock")
run(["--scenario", "/nonexistent/none.toml", "--node", "1", "--bus", "inproc:gw01"], 2, "scenario")
run(["--scenario", scen, "--node", "4", "--bus", "inproc:gw01"], 2, "has vehicles 1..3")
run(["--scenario", scen, "--node", "1", "--bus", "carrier-pigeon:gw01"], 2, "--bus")
run(["--scenario", scen, "--node", "1", "--bus", "inproc:gw01", "--trace", "/nonexistent/dir/x.log"], 2, "--trace")
run(["--help"], 0, "--scenario", stream="stdout")
p = run(["--scenario", scen, "--node", "2", "--bus", "inproc:gw01", "--host-timeout", "0.3"], 3, "host silent")
for needle in ("RAM: EcuNode", "greenwave-ecu node 2: ticks 0"):
    if needle not in p.stdout:
        failures.append(f"silent host: stdout lacks {needle!r}: {p.stdout}")

if failures:
    print("\n\n".join(failures))
    sys.exit(1)
print("greenwave-ecu argument checks: all passed")
