#!/usr/bin/env bash
# A dataset made by a Slurm job array: task K of N makes shard K/N into
# OUT/part_K; then `dafctl merge` joins the parts (docs/slurm.md).
#
#   sbatch --array=0-3 tools/slurm/dataset.sbatch DAFCTL CONFIG OUT [dafctl dataset options...]
#   dafctl merge --out OUT/merged OUT/part_0 ... OUT/part_3
#SBATCH --job-name=daf-dataset
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
dafctl=$1 config=$2 out=$3
shift 3
: "${SLURM_ARRAY_TASK_ID:?run it as a job array: sbatch --array=0-(N-1)}"
"$dafctl" dataset --config "$config" --out "$out/part_$SLURM_ARRAY_TASK_ID" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
