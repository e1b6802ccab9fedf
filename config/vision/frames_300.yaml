# The benchmark's 300-pixel camera: the views the shipped segmenter is evaluated on at the
# agent's default camera (its training views, frames_large.yaml, are 256 px).
# Rendered frames for the segmenter (dafctl frames). Views of trials in each
# split's rooms; aimed_share of them look at an object on the floor from
# 0.5 to 3 m, the rest are random poses. The camera is the agent's
# (config/sim/serve.yaml).
families: [kitchen, study]
counts: {train: 0, val: 300, test: 600}
seed: 1
aimed_share: 0.7
camera: {width: 300, height: 300, fov_deg: 90, mount_height: 1.2, tilt_deg: 30}
