#include "arg_lists.hpp"

#include <cmath>
#include <sstream>

#include "daf/config/config_error.hpp"

namespace daf::dafctl {
namespace {

std::vector<std::string> parts(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) out.push_back(part);
  return out;
}

}  // namespace

std::vector<std::string> comma_list(const std::string& text) {
  std::vector<std::string> out;
  for (auto& p : parts(text))
    if (!p.empty()) out.push_back(std::move(p));
  return out;
}

std::vector<std::string> comma_names(const std::string& text, const std::string& flag, std::size_t count) {
  auto out = parts(text);
  if (out.size() != count)
    throw config::ConfigError(flag + " " + text + ": expected " + std::to_string(count) + " comma-separated names");
  return out;
}

std::vector<double> comma_numbers(const std::string& text, const std::string& flag, std::size_t count,
                                  std::size_t count_alt) {
  std::vector<double> out;
  for (const auto& part : parts(text)) {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !std::isfinite(v))
      throw config::ConfigError(flag + " " + text + ": '" + part + "' is not a finite number");
    out.push_back(v);
  }
  if (out.size() != count && (count_alt == 0 || out.size() != count_alt))
    throw config::ConfigError(flag + " " + text + ": expected " + std::to_string(count) +
                               (count_alt ? " or " + std::to_string(count_alt) : "") + " comma-separated numbers");
  return out;
}

}  // namespace daf::dafctl
