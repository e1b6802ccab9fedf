#pragma once
// The agent library's inputs from their messages, one converter per message
// kind, shared by the agent process and `dafctl eval-nav`.
#include <vector>

#include "daf/agent/cost_grid.hpp"
#include "daf/agent/search_policy.hpp"
#include <daf_msgs/Maps.h>

namespace daf::agent {

Grid grid_of(const daf_msgs::OccupancyGrid& m);
std::vector<CandidateObs> candidates_of(const daf_msgs::ObjectCandidates& m);
// The loss map with its belief, ready for percentile_at (prepared).
LossField loss_field_of(const daf_msgs::LossMap& m);

}  // namespace daf::agent
