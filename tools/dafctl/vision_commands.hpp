#pragma once
// `dafctl frames`, `dafctl train-seg`, `dafctl eval-seg`: the segmenter's
// data, training and evaluation.
#include <CLI/CLI.hpp>

#include <functional>

namespace daf::dafctl {

void add_vision_commands(CLI::App& app, std::function<int()>& action);

}  // namespace daf::dafctl
