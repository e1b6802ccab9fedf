#pragma once
// `dafctl eval-nav`: the navigation evaluation of the paper's tables IV and
// VI, with the real component processes over DDS.
#include <CLI/CLI.hpp>

#include <functional>

namespace daf::dafctl {

void add_nav_commands(CLI::App& app, std::function<int()>& action);

}  // namespace daf::dafctl
