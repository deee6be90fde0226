#!/usr/bin/env bash
# Long libFuzzer campaign: each target of tests/fuzz in turn (one at a time, nice 19) for
# RUNS executions or SECONDS, whichever comes first, starting from the committed corpus.
# Prints per target: executions, wall time, exec/s, coverage (libFuzzer's cov = covered
# edges of the instrumented code, ft = coverage features) and the crash artifacts, if any.
#   tools/fuzz_campaign.sh [-r RUNS] [-t SECONDS] [-b FUZZ_BUILD_DIR] [TARGET...]
# The build dir is the clang tree (<dev build>/fuzz, or any -DGREENWAVE_FUZZ=ON build).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
runs=10000000 secs=3600 build="$here/build/dev/fuzz"
while getopts "r:t:b:" o; do
  case $o in r) runs=$OPTARG ;; t) secs=$OPTARG ;; b) build=$OPTARG ;; *) exit 2 ;; esac
done
shift $((OPTIND - 1))
targets=("$@")
((${#targets[@]})) || targets=(frame_decoder e2e_receiver isotp_receiver traj_table candump_line scenario_toml bus_uri slcan_parser)
# Input size caps: enough for every structure the target parses (a full ISO-TP transfer of a
# short table, a scenario file), small enough to keep the execution rate up.
declare -A maxlen=([frame_decoder]=1024 [e2e_receiver]=1024 [isotp_receiver]=2200 [traj_table]=4096
                   [candump_line]=256 [scenario_toml]=8192 [bus_uri]=128
                   [slcan_parser]=512)
out="$here/build/fuzz-campaign"
mkdir -p "$out"
printf '%-16s %12s %8s %9s %6s %7s %s\n' target execs wall_s exec/s cov ft crashes
for t in "${targets[@]}"; do
  bin="$build/tests/fuzz/fuzz_$t"
  [[ -x $bin ]] || { echo "missing $bin (build the fuzz tree first)" >&2; exit 2; }
  dict=()
  [[ -f $here/tests/fuzz/$t.dict ]] && dict=(-dict="$here/tests/fuzz/$t.dict")
  mkdir -p "$out/corpus-$t"
  log="$out/$t.log"
  start=$(date +%s)
  set +e
  ASAN_OPTIONS=detect_leaks=1 nice -n 19 "$bin" -runs="$runs" -max_total_time="$secs" -max_len="${maxlen[$t]}" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$out/$t-" "${dict[@]}" \
    "$out/corpus-$t" "$here/tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  wall=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: //p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: //p' "$log")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  crashes=$(find "$out" -maxdepth 1 \( -name "$t-crash-*" -o -name "$t-leak-*" -o -name "$t-timeout-*" -o -name "$t-oom-*" \) | wc -l)
  printf '%-16s %12s %8s %9s %6s %7s %s%s\n' "$t" "${execs:-?}" "$wall" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$crashes" \
    "$([[ $rc -ne 0 ]] && echo " (exit $rc, see $log)")"
done
