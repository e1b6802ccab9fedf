#pragma once
// The DAF's commands: `dafctl train`, `dafctl eval-sound`, `dafctl lossmap`.
#include <CLI/CLI.hpp>

#include <functional>

namespace daf::dafctl {

void add_model_commands(CLI::App& app, std::function<int()>& action);

}  // namespace daf::dafctl
