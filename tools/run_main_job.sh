#!/usr/bin/env bash
# The main job: the paper's platoon study end to end. Installs dependencies, builds the
# `release` preset, runs paper-I and paper-II — each with 20 greenwave-ecu processes and the
# host on the embedded default transport (ubus), in lockstep — and compares them with the
# paper, then with the SUMO baseline (greenwave baseline). Results land in results/paper-I/ and
# results/paper-II/, the baselines in results/paper-I-baseline/ and results/paper-II-baseline/.
# A scenario name or .toml path as argument runs just that scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target greenwave greenwave-ecu gw_instr_workload
gw=./build/release/sim_host/cli/greenwave
if [[ $# -gt 0 ]]; then
  name=$(basename "$1" .toml)
  exec "$gw" run --scenario "$1" --out "results/$name"
fi
"$gw" run --scenario paper-I --out results/paper-I
"$gw" run --scenario paper-II --out results/paper-II
echo
echo "== Scenario I -> II, ours beside the paper's =="
"$gw" compare results/paper-I results/paper-II
echo
echo "== greenwave against the SUMO baseline: Krauss leader at the limit, CACC followers (docs/sumo.md) =="
for sc in paper-I paper-II; do
  "$gw" baseline --scenario "$sc" --out "results/$sc-baseline" --against "results/$sc" || echo "baseline $sc: FAIL (see the lines above)"
done
echo
echo "== Profile of the paper-II ECUs (docs/profiling.md) =="
# The machine's own noise first: gaps a running thread loses without a context switch or a
# CPU-time deficit, which the profile's "not preempted" label cannot see.
./build/release/tools/noise_probe/greenwave-noise-probe --seconds 10 || echo "noise probe: FAIL"
tools/callgrind_tasks.py --workload ./build/release/tests/profiling/gw_instr_workload \
  --out results/paper-II/instructions.json
tools/static_ram.py build/release --out results/paper-II/static_ram.json
tools/plot_exec_histogram.py results/paper-II results/paper-II/exec_histogram.png
"$gw" profile results/paper-II || echo "profile: FAIL (see the lines above and results/paper-II/profile.json)"
