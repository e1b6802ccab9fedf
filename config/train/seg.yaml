# The segmenter (models/seg): dafctl train-seg --config config/train/seg.yaml --data data/frames_large --out models/seg
# (models/seg_4k: --data data/frames --set epochs=20)
model:
  channels: [16, 32, 64]     # encoder widths at 1/2, 1/4, 1/8 resolution
  decoder_channels: 32
  use_depth: true            # RGB-D input
  depth_scale: 5.0
epochs: 12                   # an epoch: one random crop per frame
batch_size: 16
crop: 128                    # training crops; evaluation on whole frames
learning_rate: 0.002
final_learning_rate_fraction: 0.05
weight_decay: 0.0001
class_weight_power: 0.5      # cross-entropy weights (frequency)^-0.5: small objects count
seed: 1
threads: 0                   # 0: every core
