#!/usr/bin/env bash
# The main job: the paper's Scenario II platoon end to end. Installs dependencies, builds the
# `release` preset and runs `greenwave run`; results land in results/paper-II/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target greenwave
./build/release/sim_host/cli/greenwave run --scenario "${1:-paper-II}" --out "results/${1:-paper-II}"
