#pragma once
// `dafctl features`: the DAF's sound features of a WAV file as .npy arrays.
#include <CLI/CLI.hpp>

#include <functional>

namespace daf::dafctl {

void add_audio_commands(CLI::App& app, std::function<int()>& action);

}  // namespace daf::dafctl
