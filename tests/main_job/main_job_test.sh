#!/usr/bin/env bash
# tools/run_main_job.sh on a clean build folder, reduced (GREENWAVE_MAIN_JOB_QUICK=1: the short
# test scenarios) but through every step: the job builds every executable it uses and every
# step passes (exit 0, all named; the profile's timing verdict alone may fail, see below). Then, with valgrind made to fail (a stand-in first on PATH),
# it still runs every later step, exits 1 and names the step that failed.
#   main_job_test.sh WORK_DIR       (WORK_DIR is emptied first)
set -uo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$1
rm -rf "$work"
mkdir -p "$work/bin"
export GREENWAVE_MAIN_JOB_QUICK=1 GREENWAVE_MAIN_JOB_BUILD=$work/build GREENWAVE_MAIN_JOB_RESULTS=$work/results
steps="'bootstrap' 'configure' 'build' 'run short-I' 'run short-II' 'compare' 'baseline short-I' 'baseline short-II' 'noise probe' 'instructions' 'static RAM' 'exec histogram' 'profile'"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$src/tools/run_main_job.sh" > "$work/pass.log" 2>&1
rc=$?
grep -F "main job:" "$work/pass.log"
# The profile's verdict judges host timing against the task budgets, and on a shared VM a gap
# no label sees can make one release overrun (docs/profiling.md "The floor"): the one step
# whose failure this test accepts, provided it ran to its verdict. Everything else must pass.
if grep -qxF "main job: FAILED: 1 of 13 steps: 'profile'" "$work/pass.log" && grep -q "^PROFILE FAIL" "$work/pass.log"; then
  echo "main_job_test: note: the profile judged this machine's timing over budget (accepted: a timing verdict)"
else
  [[ $rc -eq 0 ]] || fail "exit $rc on a clean build folder; the log ends:$(echo; tail -n 30 "$work/pass.log")"
  grep -qxF "main job: all 13 steps passed: $steps" "$work/pass.log" || fail "the steps that passed are not all 13"
fi

printf '#!/bin/sh\necho "valgrind: made to fail by main_job_test.sh" >&2\nexit 1\n' > "$work/bin/valgrind"
chmod +x "$work/bin/valgrind"
PATH=$work/bin:$PATH "$src/tools/run_main_job.sh" > "$work/fail.log" 2>&1
rc=$?
grep -F "main job:" "$work/fail.log"
[[ $rc -eq 1 ]] || fail "exit $rc with a failing step, expected 1"
grep -qxF "main job: FAILED: 1 of 13 steps: 'instructions'" "$work/fail.log" || fail "the failed step is not named at the end"
# The steps after it ran: the profile's verdict line is there.
sed -n "/step 'instructions' FAILED/,\$p" "$work/fail.log" | grep -qE "^PROFILE (PASS|FAIL)" ||
  fail "the steps after the failed one did not run"
[[ $fails -eq 0 ]] && echo "all ok" && rm -rf "$work"
[[ $fails -eq 0 ]]
