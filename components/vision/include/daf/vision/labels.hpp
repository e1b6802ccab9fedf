#pragma once
// Frame labels as the simulator contract defines them (RgbdFrame.category):
// 0 background, 1 furniture, 2 + c object category c (daf/taxonomy.hpp).
#include <cstdint>

#include "daf/taxonomy.hpp"

namespace daf::vision {

constexpr std::uint8_t kLabelBackground = 0, kLabelFurniture = 1, kLabelFirstCategory = 2;
constexpr int kSegClasses = kLabelFirstCategory + kNumCategories;

}  // namespace daf::vision
