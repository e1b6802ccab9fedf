#!/usr/bin/env bash
# Two 4-task Slurm job arrays on a single-node cluster of the test's own
# (tools/slurm/local_cluster.sh): one makes a dataset in shards, the other
# plays an evaluation in shards (each task a whole stack over DDS); `dafctl
# merge` joins each, and the results equal the unsharded runs: the same
# index lines, WAV bytes and dataset.json; the same metrics and, but for
# wall times, the same episode records. Prints the wall times.
#   test_slurm.sh DAFCTL SOURCE_DIR WORK_DIR
set -euo pipefail
dafctl=$(readlink -f "$1") src=$(readlink -f "$2") work=$(mkdir -p "$3" && readlink -f "$3")
count=${DAF_SLURM_TEST_COUNT:-16}
rm -rf "$work" && mkdir -p "$work"
config="$src/config/dataset/default.yaml"
episodes=${DAF_SLURM_TEST_EPISODES:-4}
port=$((6000 + ($$ % 600) * 2))  # below the RTPS ports (7400 + 250 d + ...) of the DDS tests beside it

# A DDS domain of the test's own (the flock protocol of tests/support/test_domain.hpp),
# held while this script runs; the jobs inherit DAF_DOMAIN_ID through sbatch.
mkdir -p -m 1777 /tmp/daf_test_domains
for i in $(seq 0 231); do
  d=$((1 + (RANDOM + i) % 232))
  exec {lock}>"/tmp/daf_test_domains/domain_$d.lock"
  flock -n "$lock" && { export DAF_DOMAIN_ID=$d; break; }
  exec {lock}>&-
done
[ -n "${DAF_DOMAIN_ID:-}" ] || { echo "FAIL: every DDS domain is held by a running test"; exit 1; }
unset DAF_TOPIC_PREFIX
# Waits up to 300 s for the job array $1 to leave the queue.
wait_for_array() {
  for _ in $(seq 1 600); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return
    sleep 0.5
  done
  echo "FAIL: the array $1 did not finish in 300 s"
  squeue
  exit 1
}
eval_args=(--episodes "$episodes" --seed 5 --split val --variants random --segmentation oracle)

"$dafctl" dataset --config "$config" --out "$work/whole" --count "$count" --jobs "$(nproc)" >"$work/whole.log"
t0=$(date +%s.%N)
"$dafctl" dataset --config "$config" --out "$work/whole_timed" --count "$count" --jobs "$(nproc)" >>"$work/whole.log"
t1=$(date +%s.%N)

eval "$("$src/tools/slurm/local_cluster.sh" start "$work/cluster" "$port")"
trap '"$src/tools/slurm/local_cluster.sh" stop "$work/cluster"' EXIT
t2=$(date +%s.%N)
job=$(cd "$work" && sbatch --parsable --array=0-3 "$src/tools/slurm/dataset.sbatch" "$dafctl" "$config" "$work/sharded" --count "$count")
wait_for_array "$job"
t3=$(date +%s.%N)
"$dafctl" merge --out "$work/sharded/merged" "$work"/sharded/part_{0,1,2,3}

# The evaluation: the random agent draws at every exploration goal, so an
# episode that depended on the episodes before it would differ.
t_eval=$(date +%s.%N)
"$dafctl" eval-nav "${eval_args[@]}" --out "$work/eval_whole" >"$work/eval_whole.log" 2>&1 || { echo "FAIL: the unsharded eval-nav"; tail "$work/eval_whole.log"; exit 1; }
t4=$(date +%s.%N)
job=$(cd "$work" && sbatch --parsable --array=0-3 "$src/tools/slurm/eval_nav.sbatch" "$dafctl" "$work/eval_sharded" "${eval_args[@]}")
wait_for_array "$job"
t5=$(date +%s.%N)
"$dafctl" merge --out "$work/eval_sharded/merged" "$work"/eval_sharded/part_{0,1,2,3} >"$work/eval_merge.log" 2>&1 ||
  { echo "FAIL: the evaluation's parts did not merge"; cat "$work/eval_merge.log" "$work"/daf-eval-nav-*.out; exit 1; }

fail=0
cmp <(sort "$work/whole/index.jsonl") <(sort "$work/sharded/merged/index.jsonl") || { echo "FAIL: the index lines differ"; fail=1; }
cmp "$work/whole/dataset.json" "$work/sharded/merged/dataset.json" || { echo "FAIL: dataset.json differs"; fail=1; }
for f in "$work"/whole/audio/*.wav; do
  cmp -s "$f" "$work/sharded/merged/audio/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; fail=1; }
done
n=$(wc -l <"$work/sharded/merged/index.jsonl")
[ "$n" -eq "$count" ] || { echo "FAIL: $n instances merged, expected $count"; fail=1; }
/usr/bin/python3 - "$work/eval_whole" "$work/eval_sharded/merged" <<'PY' || fail=1
import json, sys
whole, merged = (json.load(open(d + "/evaluation.json"))["splits"]["val"]["random"] for d in sys.argv[1:])
keys = ["sr", "spl", "sna", "spl_toolkit", "sna_toolkit", "episodes", "timeouts", "wrong_claims", "episodes_without_claim"]
# The fusion counts are what eval-nav saw live: compared when neither run missed an episode's last candidates.
if whole["fusion_episodes_missed"] == 0 and merged["fusion_episodes_missed"] == 0:
    keys += ["objects_seen_within_2m", "objects_with_candidate_within_2m", "objects_with_top1_within_2m"]
else:
    print(f"note: fusion counts not compared ({whole['fusion_episodes_missed']} and {merged['fusion_episodes_missed']} episodes missed)")
bad = [k for k in keys if whole[k] != merged[k]]
def records(d):
    out = [json.loads(line) for line in open(d + "/val_random.jsonl")]
    for r in out:
        r.pop("wall_seconds", None)
    return out
if records(sys.argv[1]) != records(sys.argv[2]):
    bad.append("the episode records")
for k in bad:
    print(f"FAIL: the merged evaluation's {k} differ: {whole.get(k)} against {merged.get(k)}" if k in keys else f"FAIL: {k} differ")
sys.exit(1 if bad else 0)
PY
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" -v n="$count" 'BEGIN {
  printf "unsharded: %d sounds in %.2f s; 4-task array on the local Slurm: %.2f s (%.2f x)\n", n, b - a, d - c, (d - c) / (b - a) }'
awk -v a="$t_eval" -v b="$t4" -v c="$t4" -v d="$t5" -v n="$episodes" 'BEGIN {
  printf "unsharded: %d episodes in %.2f s; 4-task array on the local Slurm: %.2f s (%.2f x)\n", n, b - a, d - c, (d - c) / (b - a) }'
[ "$fail" -eq 0 ] && echo "pass: the merged shards equal the unsharded dataset ($n instances) and evaluation ($episodes episodes)"
exit "$fail"
