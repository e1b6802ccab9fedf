#!/usr/bin/env bash
# Reproduces every shipped model from the project's own simulated data:
# the four datasets, then the DAF, the modular predictor, the ablation
# variants and the cross-family models; then the frames and the
# segmenter. Each step resumes where an
# interrupted run stopped, and a finished one is skipped.
#   tools/train_models.sh [DATA_DIR=data] [MODELS_DIR=models]
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-data}
MODELS=${2:-models}
DAFCTL=${DAFCTL:-build/release/bin/dafctl}

for set in large default kitchen_all study_all; do
  "$DAFCTL" dataset --config "config/dataset/$set.yaml" --out "$DATA/$set"
done

train() {  # NAME DATASET [--set KEY=VALUE ...]
  local name=$1 data=$2
  shift 2
  echo "== $name (on $data)"
  "$DAFCTL" train --config config/train/daf.yaml --data "$DATA/$data" --out "$MODELS/$name" "$@"
}
# The shipped pair: data/large (18000 training sounds) since 2026-12-21;
# on data/default (8000) from 2026-12-17 (docs/daf.md, "Three times the
# sounds").
train daf large
train modular_predictor large --set model.generator=false --set model.target=psd
# The paper's variants, in the paper's configuration (no belief head, no
# range cues), trained again on the present objects on 2026-12-21 except
# daf_generator_512, whose file predates the object shapes of 2026-12-16.
PAPER=(--set model.position_mixture=0 --set loss_weights.position_nll=0 --set "model.input.onset_windows=[]"
       --set model.range_cue_bands=0 --set model.target=psd)
train daf_8k default "${PAPER[@]}"
train modular_predictor_8k default "${PAPER[@]}" --set model.generator=false
train daf_stft_target default "${PAPER[@]}" --set model.target=stft
train daf_generator_512 default "${PAPER[@]}" --set model.generator_width=512
# The cross-family models, as the shipped pair (belief head, range cues and
# belief calibration on their own family's validation rooms): the agent's
# belief search runs on them in eval-nav's cross-family splits.
train daf_kitchen kitchen_all
train modular_kitchen kitchen_all --set model.generator=false --set model.target=psd
train daf_study study_all
train modular_study study_all --set model.generator=false --set model.target=psd

# The segmenter (docs/vision.md): rendered frames, the two stages, then its
# detector model measured on the test frames and stored in its manifest.
"$DAFCTL" frames --config config/vision/frames_large.yaml --out "$DATA/frames_large"
echo "== seg (on frames_large)"
"$DAFCTL" train-seg --config config/train/seg.yaml --data "$DATA/frames_large" --out "$MODELS/seg"
"$DAFCTL" eval-seg --model "$MODELS/seg" --data "$DATA/frames_large" --split test --store-detector
"$DAFCTL" eval-seg --model "$MODELS/seg" --data "$DATA/frames_large" --split test --json docs/eval/eval_seg_test.json
