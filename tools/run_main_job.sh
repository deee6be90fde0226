#!/usr/bin/env bash
# The main job: the paper's platoon study end to end. Installs dependencies, builds the
# `release` preset, runs paper-I and paper-II — each with 20 greenwave-ecu processes and the
# host on the embedded default transport (ubus), in lockstep — and compares them with the
# paper, then with the SUMO baseline (greenwave baseline), then profiles the paper-II ECUs.
# Results land in results/paper-I/ and results/paper-II/, the baselines in
# results/paper-I-baseline/ and results/paper-II-baseline/.
# A scenario name or .toml path as argument runs just that scenario.
#
# Every step runs, also after one has failed (a step that needs a failed one's output then
# fails too); the job ends with the list of the steps that failed and exits 1 if there is one.
#
# For the tests (tests/main_job): GREENWAVE_MAIN_JOB_QUICK=1 takes every step on the short test
# scenarios (tests/strategy/platoon_short.toml as "I", tests/bus_run/short.toml as "II") with a
# 1 s noise probe and 5 callgrind releases; GREENWAVE_MAIN_JOB_BUILD=DIR configures and builds
# the release preset in DIR instead of build/release; GREENWAVE_MAIN_JOB_RESULTS=DIR writes
# there instead of results/.
set -uo pipefail
cd "$(dirname "$0")/.."

build=${GREENWAVE_MAIN_JOB_BUILD:-build/release}
results=${GREENWAVE_MAIN_JOB_RESULTS:-results}
quick=${GREENWAVE_MAIN_JOB_QUICK:-0}
gw=$build/sim_host/cli/greenwave
# Every executable a step below uses is built here.
targets=(greenwave greenwave-ecu gw_instr_workload greenwave-noise-probe)

failed=()
passed=()
# step NAME COMMAND...: runs the command; a failure is reported at once and again at the end.
step() {
  local name=$1 rc
  shift
  "$@"
  rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "main job: step '$name' FAILED (exit $rc)" >&2
    failed+=("$name")
  else
    passed+=("$name")
  fi
  return 0
}

configure() {
  if [[ $build == build/release ]]; then
    cmake --preset release >/dev/null
  else
    cmake --preset release -B "$build" >/dev/null
  fi
}

step bootstrap tools/bootstrap
step configure configure
step build cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"

if [[ $# -gt 0 ]]; then
  name=$(basename "$1" .toml)
  [[ ${#failed[@]} -eq 0 ]] || { echo "main job: FAILED steps: ${failed[*]}" >&2; exit 1; }
  exec "$gw" run --scenario "$1" --out "$results/$name"
fi

if [[ $quick == 1 ]]; then
  runs=(tests/strategy/platoon_short.toml tests/bus_run/short.toml)
  names=(short-I short-II)
  noise_s=1
  releases=(--releases 5 --solve-scenario tests/bus_run/short.toml)
else
  runs=(paper-I paper-II)
  names=(paper-I paper-II)
  noise_s=10
  releases=()
fi
mkdir -p "$results"
for i in 0 1; do
  step "run ${names[$i]}" "$gw" run --scenario "${runs[$i]}" --out "$results/${names[$i]}"
done
echo
echo "== Scenario I -> II, ours beside the paper's =="
step compare "$gw" compare "$results/${names[0]}" "$results/${names[1]}"
echo
echo "== greenwave against the SUMO baseline: Krauss leader at the limit, CACC followers (docs/sumo.md) =="
for i in 0 1; do
  step "baseline ${names[$i]}" "$gw" baseline --scenario "${runs[$i]}" --out "$results/${names[$i]}-baseline" \
    --against "$results/${names[$i]}"
done
echo
echo "== Profile of the ${names[1]} ECUs (docs/profiling.md) =="
prof=$results/${names[1]}
# The machine's own noise first: gaps a running thread loses without a context switch or a
# CPU-time deficit, which the profile's "not preempted" label cannot see.
step "noise probe" "$build/tools/noise_probe/greenwave-noise-probe" --seconds "$noise_s"
step instructions tools/callgrind_tasks.py --workload "$build/tests/profiling/gw_instr_workload" "${releases[@]}" \
  --out "$prof/instructions.json"
step "static RAM" tools/static_ram.py "$build" --out "$prof/static_ram.json"
step "exec histogram" tools/plot_exec_histogram.py "$prof" "$prof/exec_histogram.png"
step profile "$gw" profile "$prof"

echo
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "main job: FAILED: ${#failed[@]} of $((${#failed[@]} + ${#passed[@]})) steps:$(printf " '%s'" "${failed[@]}")" >&2
  exit 1
fi
echo "main job: all ${#passed[@]} steps passed:$(printf " '%s'" "${passed[@]}")"
