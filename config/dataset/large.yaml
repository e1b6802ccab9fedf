# A larger dataset: three times the default instances over the same rooms (experiment: does more data per room reduce the held-out-room error?).
# Without --split, instance k belongs to train (k mod 8 in 0..5), val (6) or
# test (7), i.e. 6000 / 1000 / 1000 as in the benchmark, and is drawn from
# that split's rooms (config/sim/<family>.yaml). With --split NAME every
# instance is drawn from that split's rooms.
families: [kitchen, study]
rooms: split        # split: the split's rooms; all: every room of the families (cross-family sets)
count: 24000
seed: 2
