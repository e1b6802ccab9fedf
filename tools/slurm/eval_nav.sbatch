#!/usr/bin/env bash
# A navigation evaluation by a Slurm job array: task K of N plays the
# episodes k with k mod N == K (eval-nav --shard K/N) into OUT/part_K; then
# `dafctl merge` joins the parts into the unsharded run's figures
# (docs/slurm.md). Each task starts the whole stack of its own (sim_bridge,
# the sound models, vision_mapper, the agent) on DDS topics of its own
# (eval-nav prefixes them with its process id) and in a DDS domain of its
# own (eval-nav leases one no other process on the node holds for each of
# its stacks, with --jobs too, when DAF_DOMAIN_ID is not set), so tasks on
# one node never hear each other, nor discover each other, nor feel each
# other's exit (with Fast DDS 2.9 a stack that ended beside another in one
# domain could leave a shared-memory listener of the other spinning on its
# vanished segment, taking no more frames: docs/reliability.md).
#
#   sbatch --array=0-3 tools/slurm/eval_nav.sbatch DAFCTL OUT [dafctl eval-nav options...]
#   dafctl merge --out OUT/merged OUT/part_0 ... OUT/part_3
#SBATCH --job-name=daf-eval-nav
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
dafctl=$1 out=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?run it as a job array: sbatch --array=0-(N-1)}"
# One prefix or domain for every task (sbatch passes the submitting shell's
# environment on) would join their stacks.
unset DAF_TOPIC_PREFIX DAF_DOMAIN_ID
"$dafctl" eval-nav --out "$out/part_$SLURM_ARRAY_TASK_ID" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "$@"
