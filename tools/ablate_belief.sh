#!/usr/bin/env bash
# The acoustic belief's ablation (docs/daf.md): one change at a time (the
# mixture head, then the range cues into the encoder, then the onset PSDs in
# the generator's target), and the modular predictor with the same encoder;
# trained on
# data/default's training rooms and scored on its validation rooms (the
# choices are tuned there); then, for the report only, every variant beside
# the shipped models (tools/train_models.sh) on held-out test rooms of a
# seed no choice saw. Resumable: a finished model
# is skipped, an interrupted one resumes from its checkpoint.
#   tools/ablate_belief.sh [DATA_DIR=data] [OUT=data/ablation]
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-data}
OUT=${2:-data/ablation}
DAFCTL=${DAFCTL:-build/release/bin/dafctl}
"$DAFCTL" dataset --config config/dataset/default.yaml --out "$DATA/default"

MIX=(--set model.position_mixture=4 --set loss_weights.position_nll=1)
ONSET=(--set "model.input.onset_windows=[512,1024]")
CUES=(--set model.range_cue_bands=16)
TARGET=(--set model.target=psd+onset)
train() {  # NAME [--set KEY=VALUE ...]
  local name=$1
  shift
  echo "== $name"
  "$DAFCTL" train --config config/train/daf.yaml --data "$DATA/default" --out "$OUT/$name" "$@"
}
train a0_paper --set model.position_mixture=0 --set loss_weights.position_nll=0 --set "model.input.onset_windows=[]" \
  --set model.range_cue_bands=0 --set model.target=psd
train a1_mixture "${MIX[@]}" --set "model.input.onset_windows=[]" --set model.range_cue_bands=0 --set model.target=psd
train a2_mixture_cues "${MIX[@]}" "${ONSET[@]}" "${CUES[@]}" --set model.target=psd
train a4_all "${MIX[@]}" "${ONSET[@]}" "${CUES[@]}" "${TARGET[@]}"
train modular_a2 --set model.generator=false "${MIX[@]}" "${ONSET[@]}" "${CUES[@]}" --set model.target=psd

[ "${SKIP_EVAL:-0}" = 1 ] && exit 0  # trainings only
"$DAFCTL" eval-sound --model "$OUT/a4_all" --modular "$OUT/modular_a2" --data "$DATA/default" --split val \
  --inversion-count 100 --json docs/eval/ablation_belief_val.json \
  --ablation "a0_paper=$OUT/a0_paper" --ablation "a1_mixture=$OUT/a1_mixture" \
  --ablation "a2_mixture_cues=$OUT/a2_mixture_cues" \
  --ablation "modular_a2=$OUT/modular_a2"

# The report: held-out test rooms of a fresh seed (docs/daf.md, Results).
# a0's configuration is models/daf_8k's; a4 and modular_a2 are the recipes
# of models/daf and models/modular_predictor on these 8000 sounds (the
# shipped pair until 2026-12-21, when the recorded run was made with them).
"$DAFCTL" dataset --config config/dataset/large.yaml --split test --count 3000 --seed 1217 --out "$DATA/test_seed1217"
mkdir -p results
"$DAFCTL" eval-sound --model "$OUT/a4_all" --modular "$OUT/modular_a2" --data "$DATA/test_seed1217" --split test \
  --split-name test_seed1217 --inversion-count 100 --predictions results/predictions_seed1217.jsonl \
  --json docs/eval/eval_sound_test_seed1217.json \
  --ablation a0_paper=models/daf_8k --ablation modular_paper=models/modular_predictor_8k \
  --ablation stft_target=models/daf_stft_target \
  --ablation "a1_mixture=$OUT/a1_mixture" --ablation "a2_mixture_cues=$OUT/a2_mixture_cues"
/usr/bin/python3 tools/error_decomposition.py results/predictions_seed1217.jsonl --json docs/eval/error_decomposition_seed1217.json
