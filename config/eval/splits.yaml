# The room splits of `dafctl eval-nav --split NAME` (docs/agent.md): the
# simulator's room families and split, and the two sound models (paths
# relative to the source tree). test: the held-out rooms of both families;
# val: for tuning the agent; the cross-scene splits: the models trained on
# one family, tested on the other's held-out rooms.
splits:
  test: {families: [kitchen, study], rooms: test, daf: models/daf, modular: models/modular_predictor}
  val: {families: [kitchen, study], rooms: val, daf: models/daf, modular: models/modular_predictor}
  kitchen-to-study: {families: [study], rooms: test, daf: models/daf_kitchen, modular: models/modular_kitchen}
  study-to-kitchen: {families: [kitchen], rooms: test, daf: models/daf_study, modular: models/modular_study}
