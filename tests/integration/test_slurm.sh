#!/usr/bin/env bash
# A 4-task Slurm job array makes a dataset in shards on a single-node
# cluster of the test's own (tools/slurm/local_cluster.sh), `dafctl merge`
# joins them, and the result equals the unsharded run: the same index lines,
# WAV bytes and dataset.json. Prints both wall times.
#   test_slurm.sh DAFCTL SOURCE_DIR WORK_DIR
set -euo pipefail
dafctl=$(readlink -f "$1") src=$(readlink -f "$2") work=$(mkdir -p "$3" && readlink -f "$3")
count=${DAF_SLURM_TEST_COUNT:-16}
rm -rf "$work" && mkdir -p "$work"
config="$src/config/dataset/default.yaml"
port=$((6000 + ($$ % 600) * 2))  # below the RTPS ports (7400 + 250 d + ...) of the DDS tests beside it

"$dafctl" dataset --config "$config" --out "$work/whole" --count "$count" --jobs "$(nproc)" >"$work/whole.log"
t0=$(date +%s.%N)
"$dafctl" dataset --config "$config" --out "$work/whole_timed" --count "$count" --jobs "$(nproc)" >>"$work/whole.log"
t1=$(date +%s.%N)

eval "$("$src/tools/slurm/local_cluster.sh" start "$work/cluster" "$port")"
trap '"$src/tools/slurm/local_cluster.sh" stop "$work/cluster"' EXIT
t2=$(date +%s.%N)
job=$(cd "$work" && sbatch --parsable --array=0-3 "$src/tools/slurm/dataset.sbatch" "$dafctl" "$config" "$work/sharded" --count "$count")
for _ in $(seq 1 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job")" ] || { echo "FAIL: the array $job did not finish in 300 s"; squeue; exit 1; }
t3=$(date +%s.%N)
"$dafctl" merge --out "$work/sharded/merged" "$work"/sharded/part_{0,1,2,3}

fail=0
cmp <(sort "$work/whole/index.jsonl") <(sort "$work/sharded/merged/index.jsonl") || { echo "FAIL: the index lines differ"; fail=1; }
cmp "$work/whole/dataset.json" "$work/sharded/merged/dataset.json" || { echo "FAIL: dataset.json differs"; fail=1; }
for f in "$work"/whole/audio/*.wav; do
  cmp -s "$f" "$work/sharded/merged/audio/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; fail=1; }
done
n=$(wc -l <"$work/sharded/merged/index.jsonl")
[ "$n" -eq "$count" ] || { echo "FAIL: $n instances merged, expected $count"; fail=1; }
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" -v n="$count" 'BEGIN {
  printf "unsharded: %d sounds in %.2f s; 4-task array on the local Slurm: %.2f s (%.2f x)\n", n, b - a, d - c, (d - c) / (b - a) }'
[ "$fail" -eq 0 ] && echo "pass: the merged shards equal the unsharded dataset ($n instances)"
exit "$fail"
