# The segmenter (models/seg): dafctl train-seg --config config/train/seg.yaml --data data/frames_large --out models/seg
# (the ablation of docs/vision.md without the split heads and the classifier:
#  --set model.split_heads=false --set classifier.enabled=false)
model:
  channels: [16, 32, 64]     # encoder widths at 1/2, 1/4, 1/8 resolution
  decoder_channels: 32
  use_depth: true            # RGB-D input
  depth_scale: 5.0
  split_heads: true          # a stuff head (background / furniture / object) and a category head on object pixels
classifier:                  # the second stage: each object region classified as a whole (docs/vision.md)
  enabled: true
  crop: 32                   # px of the resampled window
  channels: [16, 32, 64]
  hidden: 64
  margin: 0.5                # the window: the region's box grown by half its side each side
  mask_channels: 16          # a mask head (Mask R-CNN's): which pixels of the window are the object; 0: none
  epochs: 20
  batch_size: 128
  learning_rate: 0.002
  copies: 2                  # each training region as found and once moved and resized at random
epochs: 12                   # an epoch: one random crop per frame
batch_size: 16
crop: 128                    # training crops; evaluation on whole frames
learning_rate: 0.002
final_learning_rate_fraction: 0.05
weight_decay: 0.0001
class_weight_power: 0.5      # cross-entropy weights (frequency)^-0.5 (split heads: each head over its own classes)
seed: 1
threads: 0                   # 0: every core
