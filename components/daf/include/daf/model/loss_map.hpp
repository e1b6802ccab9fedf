#pragma once
// The loss map (paper Algorithm 1): the generator evaluated over a square
// egocentric grid with the encoder's material, category and z, each cell
// the MSE between the generated and the observed normalised PSD. The grid
// is placed in the world with the agent's pose (daf::ego_to_world).
//
// Made fast for the 2-core machine: the grid's position features are
// computed once per renderer, and the output layer folds into a W x W
// quadratic form, so a map costs the generator's trunk and no 258-wide
// output layer: ||W h + b - y||^2 = h'(W'W)h - 2h'W'(y - b) + ||y - b||^2.
#include <array>
#include <vector>

#include "daf/frames.hpp"
#include "daf/model/daf_model.hpp"
#include "daf/model/inference.hpp"

namespace daf::model {

struct LossMapGrid {
  // +-8 m around the agent: the rooms are up to 10.5 x 8.5 m, and the truth
  // lies within 8 m in both egocentric axes for 99.4 % of data/default's
  // sounds (within 5 m, the first maps' extent, for 87 %: a belief cannot
  // hold what lies off its map). 0.2 m cells: the belief's regions are
  // square metres; finer cells would only cost time.
  int cells = 80;           // per side
  double resolution = 0.2;  // m; the grid spans +-cells * resolution / 2 around the agent
  // Egocentric centre of cell (col, row): col along x (forward), row along y (left).
  std::array<double, 2> cell_centre(int col, int row) const;
  // Every cell's centre as x0, y0, x1, y1, ... in cell-index order (row * cells + col).
  std::vector<float> cell_centres() const;
  // row * cells + col of the cell holding an egocentric point; -1 off the map.
  int cell_index(const std::array<double, 2>& ego) const;
};

using daf::AgentPose;  // daf/frames.hpp

struct LossMinimum {
  int col = 0, row = 0;
  float value = 0;
  std::array<double, 2> ego{}, world{};
};

struct LossMap {
  LossMapGrid grid;
  AgentPose agent;
  std::vector<float> values;  // values[row * cells + col]
  std::vector<LossMinimum> minima;  // best first
  // World position of the grid's corner (cell (0, 0)'s outer corner) and
  // its heading: GridInfo's origin and origin_yaw.
  std::array<double, 2> origin_world() const;
};

struct MinimaOptions {
  int max_count = 5;
  double min_separation_m = 0.5;  // a weaker minimum closer than this to a better one is dropped
};

class LossMapRenderer {
 public:
  // The model must have a generator. Precomputes the grid's position features.
  LossMapRenderer(DafModel& model, const LossMapGrid& grid = {}, const MinimaOptions& minima = {});
  // `spectra`: the sound's raw Welch PSD (2 x 129), then the onset's if the
  // model's input has it (SoundInput::psd). The encoder's material and
  // category probabilities and latent mean condition the field.
  LossMap render(const Inference& inference, const std::vector<float>& spectra, const AgentPose& agent) const;
  // Multiply-adds of one map (for achieved GFLOP/s).
  double flops_per_map() const;
  const LossMapGrid& grid() const { return grid_; }

 private:
  DafModel& model_;
  LossMapGrid grid_;
  MinimaOptions minima_;
  torch::Tensor position_features_;  // cells^2 x width
  torch::Tensor gram_;               // W' W: width x width
};

// Local minima of a map (8-neighbourhood), best first, separated.
std::vector<LossMinimum> find_minima(const std::vector<float>& values, const LossMapGrid& grid, const AgentPose& agent,
                                     const MinimaOptions& options);

}  // namespace daf::model
