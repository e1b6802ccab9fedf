#include "daf/agent/from_messages.hpp"

#include <algorithm>

namespace daf::agent {

Grid grid_of(const daf_msgs::OccupancyGrid& m) {
  Grid g;
  g.width = static_cast<int>(m.info().width());
  g.height = static_cast<int>(m.info().height());
  g.resolution = m.info().resolution();
  g.origin = {m.info().origin_x(), m.info().origin_y()};
  g.cells = m.cells();
  return g;
}

std::vector<CandidateObs> candidates_of(const daf_msgs::ObjectCandidates& m) {
  std::vector<CandidateObs> out;
  for (const auto& c : m.candidates()) {
    out.push_back({{c.x(), c.y()}, c.category(), c.score(), static_cast<int>(c.cells())});
    std::copy(c.category_prob().begin(), c.category_prob().end(), out.back().category_prob.begin());
  }
  return out;
}

LossField loss_field_of(const daf_msgs::LossMap& m) {
  LossField f;
  f.resolution = m.info().resolution();
  f.yaw = m.info().origin_yaw();
  f.origin = {m.info().origin_x(), m.info().origin_y()};
  f.width = static_cast<int>(m.info().width());
  f.height = static_cast<int>(m.info().height());
  f.values = m.values();
  f.probability = m.probability();
  f.prepare();
  return f;
}

}  // namespace daf::agent
