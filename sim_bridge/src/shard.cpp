#include "daf/sim/shard.hpp"

#include "daf/config/config.hpp"

namespace daf::sim {

using config::ConfigError;

Shard Shard::parse(const std::string& spec) {
  const auto slash = spec.find('/');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 9)
      throw ConfigError("--shard " + spec + ": expected K/N with whole numbers, K in 0..N-1");
    return static_cast<std::size_t>(std::stoul(part));
  };
  if (slash == std::string::npos) throw ConfigError("--shard " + spec + ": expected K/N, K in 0..N-1");
  Shard s{number(spec.substr(0, slash)), number(spec.substr(slash + 1))};
  if (s.count == 0) throw ConfigError("--shard " + spec + ": N must be at least 1");
  if (s.index >= s.count) throw ConfigError("--shard " + spec + ": K must be in 0.." + std::to_string(s.count - 1));
  return s;
}

void check_every_shard_once(const std::vector<std::string>& names, const std::vector<Shard>& shards) {
  if (shards.empty()) throw ConfigError("merge: no parts given");
  const std::size_t n = shards[0].count;
  std::vector<int> owner(n, -1);
  for (std::size_t p = 0; p < shards.size(); ++p) {
    if (shards[p].count != n)
      throw ConfigError(names[p] + " is shard " + shards[p].str() + ", " + names[0] + " is one of " + std::to_string(n));
    if (owner[shards[p].index] >= 0)
      throw ConfigError("shard " + shards[p].str() + " is given twice: " + names[static_cast<std::size_t>(owner[shards[p].index])] + " and " +
                        names[p]);
    owner[shards[p].index] = static_cast<int>(p);
  }
  for (std::size_t k = 0; k < n; ++k)
    if (owner[k] < 0) throw ConfigError("shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");
}

}  // namespace daf::sim
