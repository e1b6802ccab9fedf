#pragma once
// A trained model on disk: DIR/model.pt (a LibTorch archive of named
// tensors) and DIR/manifest.json (how it was made, its architecture, and the
// weights' size and FNV-1a checksum). Reading checks the size, the checksum,
// and every tensor's name and shape against the architecture the manifest
// describes, and names the file and what does not match (ModelError).
#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace daf::model {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

// Parameters and buffers of a module, names prefixed.
void append_state(NamedTensors& out, const std::string& prefix, const torch::nn::Module& module);

nlohmann::json read_manifest(const std::string& dir);
// Writes model.pt atomically, then the manifest with its "weights" entry.
void write_model_files(const std::string& dir, const NamedTensors& state, nlohmann::json manifest);
// Fills `into` (already shaped by the architecture) from DIR/model.pt.
void read_weights(const std::string& dir, const nlohmann::json& manifest, const NamedTensors& into);

// A JSON file, or null when it is missing or not JSON (checkpoints, manifests).
nlohmann::json read_json_or_null(const std::string& path);
// {"cpu": model name, "cores": n}: where a model was trained, for manifests.
nlohmann::json machine_description();

}  // namespace daf::model
