#include "command_family.hpp"

#include <algorithm>
#include <utility>

namespace daf::dafctl {
namespace {

// Built on first use: registrations run during static initialisation, in
// an order across files that C++ leaves open.
std::vector<std::pair<int, FamilyMaker>>& registry() {
  static std::vector<std::pair<int, FamilyMaker>> families;
  return families;
}

}  // namespace

bool register_command_family(int order, FamilyMaker make) {
  registry().emplace_back(order, make);
  return true;
}

std::vector<std::unique_ptr<CommandFamily>> make_command_families() {
  auto sorted = registry();
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::unique_ptr<CommandFamily>> out;
  for (const auto& [order, make] : sorted) out.push_back(make());
  return out;
}

}  // namespace daf::dafctl
