#pragma once
// A list of names as error messages print it: "a, b, c".
#include <string>

namespace daf::config {

template <class Range>
std::string joined(const Range& items, const std::string& separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + std::string(item);
  return out;
}

}  // namespace daf::config
