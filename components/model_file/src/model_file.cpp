#include "daf/model/model_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "daf/io/atomic_file.hpp"

namespace daf::model {
namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

void append_state(NamedTensors& out, const std::string& prefix, const torch::nn::Module& mod) {
  for (const auto& p : mod.named_parameters(true)) out.emplace_back(prefix + p.key(), p.value());
  for (const auto& b : mod.named_buffers(true)) out.emplace_back(prefix + b.key(), b.value());
}

nlohmann::json read_manifest(const std::string& dir) {
  const std::string file = dir + "/manifest.json";
  try {
    return nlohmann::json::parse(read_bytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(file + ": not valid JSON (" + e.what() + ")");
  }
}

void write_model_files(const std::string& dir, const NamedTensors& state, nlohmann::json manifest) {
  std::filesystem::create_directories(dir);
  torch::serialize::OutputArchive archive;
  for (const auto& [name, t] : state) archive.write(name, t);
  std::ostringstream os;
  archive.save_to(os);
  const std::string bytes = os.str();
  io::write_file_atomically(dir + "/model.pt", bytes);
  manifest["weights"] = {{"file", "model.pt"}, {"bytes", bytes.size()}, {"fnv1a64", fnv1a64(bytes)}};
  io::write_file_atomically(dir + "/manifest.json", manifest.dump(2) + "\n");
}

void read_weights(const std::string& dir, const nlohmann::json& manifest, const NamedTensors& into) {
  const std::string file = dir + "/model.pt";
  const std::string bytes = read_bytes(file);
  const auto& w = manifest.value("weights", nlohmann::json::object());
  if (w.value("bytes", std::size_t{0}) != bytes.size())
    throw ModelError(file + ": " + std::to_string(bytes.size()) + " bytes, the manifest says " +
                     std::to_string(w.value("bytes", std::size_t{0})) + " (truncated or replaced)");
  if (w.value("fnv1a64", std::string()) != fnv1a64(bytes))
    throw ModelError(file + ": checksum differs from the manifest's (corrupt or replaced)");
  torch::serialize::InputArchive archive;
  try {
    std::istringstream is(bytes);
    archive.load_from(is);
  } catch (const c10::Error& e) {
    throw ModelError(file + ": not a LibTorch archive (" + e.what_without_backtrace() + ")");
  }
  torch::NoGradGuard no_grad;
  for (const auto& [name, t] : into) {
    torch::Tensor stored;
    try {
      archive.read(name, stored);
    } catch (const c10::Error&) {
      throw ModelError(file + ": has no tensor '" + name + "' that the manifest's architecture needs");
    }
    if (stored.sizes() != t.sizes()) {
      std::ostringstream os;
      os << file << ": tensor '" << name << "' is " << stored.sizes() << ", the manifest's architecture needs " << t.sizes();
      throw ModelError(os.str());
    }
    t.copy_(stored);
  }
}

nlohmann::json read_json_or_null(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

nlohmann::json machine_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string cpu = "unknown";
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {{"cpu", cpu}, {"cores", std::thread::hardware_concurrency()}};
}

}  // namespace daf::model
