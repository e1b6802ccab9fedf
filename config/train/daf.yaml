# The DAF (models/daf, on data/large): the compact encoder and the fast generator
# (docs/daf.md explains each choice and its measurements). Loss weights are
# the authors' values (from their released training code; the paper's total
# loss names them alpha..eta without values); position_nll (the mixture head's),
# the learning rate and the schedule are ours.
model:
  # onset_windows: the onset's own PSDs, the range cue (docs/daf.md, the acoustic belief)
  input: {bands: 64, frames: 64, frame_pool: 6, onset_db: -30, xcorr_window: 256, max_lag: 32, onset_windows: [512, 1024]}
  latent_dim: 8
  encoder_channels: [16, 32, 64, 64]
  encoder_hidden: 256
  dropout: 0.2
  generator: true
  target: psd+onset          # the clip's PSD and the onset PSDs: the loss map compares range cues too
  generator_width: 64
  generator_blocks: 3
  fourier_frequencies: 10
  fourier_max_wavelength_m: 16
  fourier_min_wavelength_m: 1
  polar_embedding: true
  range_cue_bands: 16        # the onset / clip level ratio per band and ear, into the encoder
  position_mixture: 4        # the encoder's own density of the position (bearing x range)
loss_weights: {category: 0.5, material: 0.5, position: 1.0, kl: 0.01, reconstruction: 10.0, position_nll: 1.0}
epochs: 30
batch_size: 64
learning_rate: 0.001
final_learning_rate_fraction: 0.05
position_noise_m: 0.05
weight_decay: 0.0001
augment_mirror: true
seed: 1
threads: 0
