#pragma once
// Top-down maps fused from RGB-D views (the maps of the Find Fallen
// modular baseline, Gan et al., CVPR 2022): a square grid in the world frame,
// centred where the episode started.
//   occupancy: points between obstacle_min_height and obstacle_max_height
//     (0.2 to 1.5 m) are obstacle hits, points below floor_max_height floor
//     hits; a cell with min_obstacle_hits obstacle hits is occupied, any
//     other cell with a hit is free (seen), the rest unknown. Explored =
//     known.
//   semantic: per cell, the object evidence of the pixels that fall in it
//     (their probability of being an object, split over the categories by
//     their category probabilities) against the evidence of floor and
//     furniture there; a cell holds an object when that evidence is large
//     enough and a large enough share. Its category is the likeliest one.
//   candidates: 8-connected components of the object cells, with their
//     evidence-weighted centroid, category distribution, score and size.
// Objectness and category are kept apart because a segmenter is far surer
// that something lies on the floor than of what it is (docs/vision.md).
// Views are fused by adding evidence, so the order of views does not matter.
#include <Eigen/Core>

#include <array>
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
  // Of the cell's evidence. A small object fills a few per cent of a 0.1 m
  // cell; 0.3 had held only with rims drawn too wide. Tuned on validation
  // rooms for the segmenter with the mask head (docs/agent.md).
  float min_object_share = 0.04f;
  float min_object_probability = 0.5f; // pixels less likely to be an object count as background
};

// The segmenter's soft output (segmenter.hpp), per pixel of a plane of
// ceil(W / scale) x ceil(H / scale): frame pixel (u, v) is plane pixel
// (u / scale, v / scale).
struct PixelProbabilities {
  const float* object = nullptr;    // P(object)
  const float* category = nullptr;  // kNumCategories planes: P(category | object)
  int scale = 1;
};

struct Candidate {
  Eigen::Vector2d position{0, 0};  // world, m
  int category = 0;                // the likeliest
  std::array<float, kNumCategories> category_prob{};  // sums to 1
  float score = 0;                 // mean object share of the cells
  int cells = 0;
  float evidence = 0;
};

// A cell's occupancy confidence from its hits (obstacle hits when occupied,
// all hits otherwise): 1 - exp(-hits / 5).
float hit_confidence(float hits);

class TopDownMap {
 public:
  explicit TopDownMap(const MapConfig& config = {}, const Eigen::Vector2d& centre = {0, 0});
  void reset(const Eigen::Vector2d& centre);

  // One view: depth, and either sure per-pixel labels (oracle) or the
  // segmenter's probabilities; with neither, occupancy only.
  void integrate(const DepthView& view, const Intrinsics& k, const CameraPose& pose, const std::uint8_t* labels = nullptr,
                 const PixelProbabilities* probs = nullptr);

  const MapConfig& config() const { return config_; }
  Eigen::Vector2d origin() const { return origin_; }  // corner of cell (0, 0)
  // Cell (col, row) of a world point, if on the grid.
  std::optional<std::pair<int, int>> cell_of(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre_of(int col, int row) const;

  std::uint8_t occupancy(int col, int row) const;
  std::vector<std::uint8_t> occupancy_cells() const;
  std::vector<float> occupancy_confidence() const;
  // The semantic layers, per cell: the likeliest category of an object cell
  // (kNoCategory elsewhere) and its object share (0 elsewhere). One pass
  // over the cells; the mapper makes them once a view and derives the
  // candidates from them.
  struct ObjectCells {
    std::vector<std::uint8_t> category;
    std::vector<float> share;
  };
  ObjectCells object_cells() const;
  std::vector<std::uint8_t> semantic_cells() const { return object_cells().category; }
  std::vector<float> semantic_confidence() const { return object_cells().share; }
  std::vector<Candidate> candidates() const { return candidates(object_cells()); }
  std::vector<Candidate> candidates(const ObjectCells& objects) const;  // objects: this map's, as it is now
  std::size_t views() const { return views_; }

 private:
  std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * static_cast<std::size_t>(config_.cells) + static_cast<std::size_t>(col); }
  void add_object(std::size_t cell, float p_object, const float* category, std::size_t pixel, std::size_t plane);

  MapConfig config_;
  Eigen::Vector2d origin_{0, 0};
  std::vector<std::uint16_t> obstacle_hits_, floor_hits_;
  std::vector<float> object_evidence_;  // cells * kNumCategories
  std::vector<std::uint8_t> has_object_;  // per cell: any object evidence (object_cells() skips the others)
  std::vector<float> other_evidence_;   // floor and furniture pixels per cell
  std::vector<WorldPoint> points_;      // scratch
  std::size_t views_ = 0;
};

}  // namespace daf::vision
