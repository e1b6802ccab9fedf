#pragma once
// Part K of N of a batch run (K in 0..N-1): the items k with k mod N == K, so
// that N machines (a Slurm job array, say) make disjoint parts whose merge is
// what one run would have made. Datasets (instances) and evaluations
// (episodes) are cut the same way.
#include <cstddef>
#include <string>
#include <vector>

namespace daf::sim {

struct Shard {
  std::size_t index = 0, count = 1;
  bool whole() const { return count == 1; }
  bool holds(std::size_t k) const { return k % count == index; }
  // How many of the items 0..total-1 this part holds.
  std::size_t size_of(std::size_t total) const { return total / count + (index < total % count ? 1 : 0); }
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
  // "K/N"; config::ConfigError naming the spec when it is malformed or K >= N.
  static Shard parse(const std::string& spec);
};

// The parts named `names` (directories, say) with their shards must be every
// K of one N exactly once; config::ConfigError naming the first part that is
// of another N, given twice, or missing otherwise.
void check_every_shard_once(const std::vector<std::string>& names, const std::vector<Shard>& shards);

}  // namespace daf::sim
