#pragma once
// Frame labels as the simulator contract defines them (RgbdFrame.category):
// 0 background, 1 furniture, 2 + c object category c (REFERENCE section 1).
#include <cstdint>

namespace daf::vision {

constexpr int kCategories = 30;
constexpr std::uint8_t kLabelBackground = 0, kLabelFurniture = 1, kLabelFirstCategory = 2;
constexpr int kSegClasses = kLabelFirstCategory + kCategories;

}  // namespace daf::vision
