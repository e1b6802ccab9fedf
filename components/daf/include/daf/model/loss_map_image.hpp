#pragma once
// A loss map as a picture: the egocentric grid with forward up and left to
// the left, dark = low loss (the paper's Figure 6 convention), the agent at
// the centre with its heading, the minima ringed (the best one filled), and
// optionally the true position as a star.
#include <array>
#include <optional>
#include <string>

#include "daf/model/loss_map.hpp"

namespace daf::model {

// Writes a PNG; throws ModelError naming the file when it cannot.
void write_loss_map_png(const LossMap& map, const std::string& path,
                        const std::optional<std::array<double, 2>>& truth_ego = std::nullopt, int scale = 5);

}  // namespace daf::model
