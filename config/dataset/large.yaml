# The shipped models' dataset (models/daf, models/modular_predictor, since 2026-12-21): 24000 instances over the same rooms as default.yaml. Three times the paper's count: the same recipe's belief errs 1.73 m on held-out test rooms when trained on default.yaml's sounds, 1.24 m on these (docs/daf.md).
# Without --split, instance k belongs to train (k mod 8 in 0..5), val (6) or
# test (7), i.e. 18000 / 3000 / 3000, and is drawn from
# that split's rooms (config/sim/<family>.yaml). With --split NAME every
# instance is drawn from that split's rooms.
families: [kitchen, study]
rooms: split        # split: the split's rooms; all: every room of the families (cross-family sets)
count: 24000
seed: 2
