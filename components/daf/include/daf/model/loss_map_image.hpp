#pragma once
// A loss map as a picture: the egocentric grid with forward up and left to
// the left, dark = low loss (the paper's Figure 6 convention), the agent at
// the centre with its heading, the minima ringed (the best one filled), and
// optionally the true position as a star; with a belief, its probability
// beside it (bright = probable, on a square-root scale so a second lobe
// shows), the belief's point estimate ringed in white.
#include <array>
#include <optional>
#include <string>

#include "daf/model/belief.hpp"
#include "daf/model/loss_map.hpp"

namespace daf::model {

// Writes a PNG; throws ModelError naming the file when it cannot.
void write_loss_map_png(const LossMap& map, const std::string& path,
                        const std::optional<std::array<double, 2>>& truth_ego = std::nullopt, int scale = 5,
                        const Belief* belief = nullptr);

}  // namespace daf::model
