# The agent variants of `dafctl eval-nav` (docs/agent.md), in the order its
# table prints them: each is the agent's settings over the launch file's.
# A variant that does not name belief_search runs the paper's rules
# (belief_search: false). `sound_sigma: modular_validation_error` is the
# Gaussian whose mean error is the modular predictor's on the validation
# rooms (its manifest's belief fit), sigma = error / sqrt(pi / 2).
variants:
  modular_baseline: {position_source: modular, category_source: modular, use_loss_map: false}
  loss_map: {position_source: modular, category_source: modular, use_loss_map: true}
  daf_position: {position_source: daf, category_source: modular, use_loss_map: false}
  daf_category: {position_source: modular, category_source: daf, use_loss_map: false}
  full_paper: {position_source: daf, category_source: daf, use_loss_map: true}
  modular_belief: {position_source: modular, category_source: modular, use_loss_map: false, belief_search: true,
                   sound_sigma: modular_validation_error}
  full: {position_source: daf, category_source: daf, use_loss_map: true, belief_search: true}
  # The bounds: the belief search told the truth (the simulator publishes it
  # on `truth`), its prior a Gaussian of 0.25 m (about a belief cell) around
  # the true place: what the search and the vision make of a perfect sound.
  oracle: {position_source: truth, category_source: truth, use_loss_map: false, belief_search: true, sound_sigma: 0.25}
  # ... and the paper's rules told the truth (the oracle before 2026-12-25).
  oracle_paper: {position_source: truth, category_source: truth, use_loss_map: false}
  random: {random: true, use_loss_map: false}
