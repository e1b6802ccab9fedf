# The DAF (models/daf, on data/large): the compact encoder and the fast generator
# (docs/daf.md explains each choice and its measurements). Loss weights are
# the authors' (their code, sjtuyinjie/DAF); learning rate and schedule are ours.
model:
  input: {bands: 64, frames: 64, frame_pool: 6, onset_db: -30, xcorr_window: 256, max_lag: 32}
  latent_dim: 8
  encoder_channels: [16, 32, 64, 64]
  encoder_hidden: 256
  dropout: 0.2
  generator: true
  target: psd
  generator_width: 64
  generator_blocks: 3
  fourier_frequencies: 10
  fourier_max_wavelength_m: 16
  fourier_min_wavelength_m: 1
  polar_embedding: true
loss_weights: {category: 0.5, material: 0.5, position: 1.0, kl: 0.01, reconstruction: 10.0}
epochs: 30
batch_size: 64
learning_rate: 0.001
final_learning_rate_fraction: 0.05
position_noise_m: 0.05
weight_decay: 0.0001
augment_mirror: true
seed: 1
threads: 0
