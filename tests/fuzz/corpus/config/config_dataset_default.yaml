# The default dataset: the paper's ~8000 instances over both families.
# Without --split, instance k belongs to train (k mod 8 in 0..5), val (6) or
# test (7), i.e. 6000 / 1000 / 1000 as in the benchmark, and is drawn from
# that split's rooms (config/sim/<family>.yaml). With --split NAME every
# instance is drawn from that split's rooms.
families: [kitchen, study]
rooms: split        # split: the split's rooms; all: every room of the families (cross-family sets)
count: 8000
seed: 1
