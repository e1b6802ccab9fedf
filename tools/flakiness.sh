#!/usr/bin/env bash
# The flakiness benchmark: run a ctest selection RUNS times with -j2, as CI
# does, and count the failures of each test. A command, not a CI test.
#
#   tools/flakiness.sh [--runs N] [--hog] [--cleaner] [--shared-shm] [--labels REGEX] [--build DIR] [--out DIR]
#
#   --runs N        runs of the selection (default 30)
#   --hog           two busy loops beside the runs (one per core of the 2-core machines)
#   --cleaner       'fastdds shm clean' every 0.2 s beside the runs, as many launches
#                   of other tests would run it
#   --shared-shm    the tests on the machine's /dev/shm (DAF_TEST_SHARED_SHM=1), not a
#                   private one each: the ablation of that isolation
#   --labels REGEX  ctest labels to run (default 'integration|interop')
#   --tests REGEX   only the tests whose names match (ctest -R)
#   --build DIR     the build tree (default build/release)
#   --out DIR       each run's ctest output (default results/flakiness)
#
# Prints one line per run and, at the end, the failures per test; exits 1 if
# any run failed. ./daf flaky runs it on a fresh build.
set -uo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."

runs=30 hog=0 cleaner=0 labels='integration|interop' tests='' build=build/release out=results/flakiness
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --hog) hog=1; shift ;;
    --cleaner) cleaner=1; shift ;;
    --shared-shm) export DAF_TEST_SHARED_SHM=1; shift ;;
    --labels) labels=$2; shift 2 ;;
    --tests) tests=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "flakiness: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
case "$runs" in ''|*[!0-9]*|0) echo "flakiness: --runs '$runs' is not a positive integer" >&2; exit 2 ;; esac
[ -d "$build" ] || { echo "flakiness: no build tree '$build' (run ./daf build)" >&2; exit 2; }
mkdir -p "$out"

hogs=()
stop_hogs() { [ ${#hogs[@]} -eq 0 ] || kill "${hogs[@]}" 2>/dev/null; }
trap stop_hogs EXIT
if [ "$hog" = 1 ]; then
  for _ in 1 2; do sh -c 'while :; do :; done' & hogs+=($!); done
  echo "flakiness: two busy loops running (pids ${hogs[*]})"
fi
if [ "$cleaner" = 1 ]; then
  sh -c 'while :; do fastdds shm clean >/dev/null 2>&1; sleep 0.2; done' & hogs+=($!)
  echo "flakiness: 'fastdds shm clean' every 0.2 s (pid $!)"
fi

declare -A failures=()
failed_runs=0
start=$(date +%s)
for ((k = 1; k <= runs; k++)); do
  log="$out/run_$k.log"
  t0=$(date +%s)
  ctest --test-dir "$build" --output-on-failure -j2 -L "$labels" ${tests:+-R "$tests"} >"$log" 2>&1
  rc=$?
  total=$(grep -oE 'out of [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+')
  # ctest lists each failure as "  12 - Suite.Name (Failed)" under "The following tests FAILED:".
  mapfile -t names < <(sed -n '/The following tests FAILED:/,$p' "$log" | sed -nE 's/^[[:space:]]*[0-9]+ - (.+) \(.*\)$/\1/p')
  for n in "${names[@]}"; do failures[$n]=$(( ${failures[$n]:-0} + 1 )); done
  [ "$rc" -eq 0 ] || failed_runs=$((failed_runs + 1))
  printf 'run %d/%d: %s tests, %d failed, exit %d, %d s%s\n' "$k" "$runs" "${total:-?}" "${#names[@]}" "$rc" \
    "$(( $(date +%s) - t0 ))" "$( [ ${#names[@]} -eq 0 ] || printf ' (%s)' "${names[*]}")"
done

echo "flakiness: $runs runs of -L '$labels' -j2$( [ "$hog" = 1 ] && echo ' beside two busy loops')$( [ "$cleaner" = 1 ] && echo ', fastdds shm clean beside')$( [ -n "${DAF_TEST_SHARED_SHM:-}" ] && echo ', shared /dev/shm'), $failed_runs failed, $(( $(date +%s) - start )) s; logs in $out/"
if [ ${#failures[@]} -eq 0 ]; then
  echo "no test failed"
else
  echo "failures per test:"
  for n in "${!failures[@]}"; do printf '  %3d  %s\n' "${failures[$n]}" "$n"; done | sort -rn
fi
[ "$failed_runs" -eq 0 ]
