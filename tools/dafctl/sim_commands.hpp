#pragma once
// `dafctl sim ...`: the embedded simulator's offline commands.
#include <CLI/CLI.hpp>

#include <functional>

namespace daf::dafctl {

// Registers `sim rir` under `app`; the chosen command is stored in `action`.
void add_sim_commands(CLI::App& app, std::function<int()>& action);

}  // namespace daf::dafctl
