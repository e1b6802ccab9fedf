#pragma once
// Top-down maps fused from RGB-D views (REFERENCE section 1, the Find
// Fallen modular baseline's maps): a square grid in the world frame,
// centred where the episode started.
//   occupancy: points between obstacle_min_height and obstacle_max_height
//     (0.2 to 1.5 m) are obstacle hits, points below floor_max_height floor
//     hits; a cell with min_obstacle_hits obstacle hits is occupied, any
//     other cell with a hit is free (seen), the rest unknown. Explored =
//     known.
//   semantic: per cell and category, the summed confidence of the object
//     pixels (labels 2 + c) that fall in it, against the evidence of floor
//     and furniture there; the most likely category and its share.
//   candidates: 8-connected components of the cells of one category, with
//     their evidence-weighted centroid, score and size.
// Views are fused by adding evidence, so the order of views does not matter.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "daf/vision/back_projection.hpp"
#include "daf/vision/labels.hpp"

namespace daf::vision {

constexpr std::uint8_t kFree = 0, kOccupied = 100, kUnknown = 255, kNoCategory = 255;

struct MapConfig {
  double resolution = 0.1;           // m per cell
  int cells = 200;                   // per side: 20 m at 0.1 m
  double obstacle_min_height = 0.2;  // m
  double obstacle_max_height = 1.5;
  double floor_max_height = 0.1;
  double object_max_height = 0.6;    // object pixels higher than this are not on the floor
  int stride = 2;                    // pixels, in both directions
  float max_depth = 6.0f;            // m: farther returns are not mapped
  int min_obstacle_hits = 3;
  float min_object_evidence = 2.0f;  // summed pixel confidence for a cell to hold an object
  float min_object_share = 0.3f;     // of the cell's evidence
  float min_label_confidence = 0.5f; // object pixels the segmenter is less sure of count as background
};

struct Candidate {
  Eigen::Vector2d position{0, 0};  // world, m
  int category = 0;
  float score = 0;                 // mean share of the cells
  int cells = 0;
  float evidence = 0;
};

class TopDownMap {
 public:
  explicit TopDownMap(const MapConfig& config = {}, const Eigen::Vector2d& centre = {0, 0});
  void reset(const Eigen::Vector2d& centre);

  // One view: depth, and per-pixel labels (nullptr: occupancy only) with
  // their confidence (nullptr: 1).
  void integrate(const DepthView& view, const Intrinsics& k, const CameraPose& pose, const std::uint8_t* labels = nullptr,
                 const float* label_confidence = nullptr);

  const MapConfig& config() const { return config_; }
  Eigen::Vector2d origin() const { return origin_; }  // corner of cell (0, 0)
  // Cell (col, row) of a world point, if on the grid.
  std::optional<std::pair<int, int>> cell_of(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre_of(int col, int row) const;

  std::uint8_t occupancy(int col, int row) const;
  std::vector<std::uint8_t> occupancy_cells() const;
  std::vector<float> occupancy_confidence() const;
  std::vector<std::uint8_t> semantic_cells() const;   // category 0..29 or kNoCategory
  std::vector<float> semantic_confidence() const;
  std::vector<Candidate> candidates() const;
  std::size_t views() const { return views_; }

 private:
  std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * static_cast<std::size_t>(config_.cells) + static_cast<std::size_t>(col); }
  // The best category of a cell and its share, or nothing.
  std::optional<std::pair<int, float>> best(std::size_t cell) const;

  MapConfig config_;
  Eigen::Vector2d origin_{0, 0};
  std::vector<std::uint16_t> obstacle_hits_, floor_hits_;
  std::vector<float> object_evidence_;  // cells * kCategories
  std::vector<float> other_evidence_;   // floor and furniture pixels per cell
  std::vector<WorldPoint> points_;      // scratch
  std::size_t views_ = 0;
};

}  // namespace daf::vision
