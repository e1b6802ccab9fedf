#pragma once
// The one definition of what the stack can find: the 30 object categories and
// the 10 audio materials, in the Find Fallen Objects benchmark's index order
// (Gan et al., "Finding Fallen Objects Via Asynchronous Audio-Visual
// Integration", CVPR 2022). The index is the one of every category and
// material array in the messages (SoundInference.idl, Maps.idl: checked
// against these counts in message_validation.cpp), the models' outputs, the
// label images (2 + category) and config/sim/objects.yaml, whose order is
// checked against kCategoryNames when it is loaded.
#include <array>
#include <string_view>

namespace daf {

inline constexpr int kNumCategories = 30;
inline constexpr int kNumMaterials = 10;

inline constexpr std::array<std::string_view, kNumCategories> kCategoryNames = {
    "bookend",     "bottle",     "bottle cork", "bowl",         "box",       "calculator",         "candle",
    "clothesbrush", "coaster",   "cup",         "flashlight battery", "fork", "golf ball",          "headphone",
    "ipod",        "jug",        "key",         "kitchen utensil", "knife",  "pen",                "pepper mill",
    "shirt button", "soda can",  "spoon",       "toaster",      "toothbrush", "toy",               "vase",
    "watch",       "wineglass"};

// The materials of the benchmark's 53 target models; the index of SoundInference.material_prob.
inline constexpr std::array<std::string_view, kNumMaterials> kMaterialNames = {
    "metal", "plastic_hard", "ceramic", "cardboard", "glass", "wood_hard", "stone", "plastic_soft_foam",
    "wood_medium", "wood_soft"};

// The index of a name, -1 when it is not one.
constexpr int category_index(std::string_view name) {
  for (int i = 0; i < kNumCategories; ++i)
    if (kCategoryNames[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}
constexpr int material_index(std::string_view name) {
  for (int i = 0; i < kNumMaterials; ++i)
    if (kMaterialNames[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}

}  // namespace daf
