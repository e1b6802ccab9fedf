#include "daf/model/sound_dataset.hpp"
#include "daf/taxonomy.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "daf/io/atomic_file.hpp"
#include "daf/io/npy.hpp"
#include "daf/model/clip_check.hpp"

namespace fs = std::filesystem;

namespace daf::model {

std::vector<std::size_t> SoundDataset::indices(const std::string& split) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (split.empty() || labels[i].split == split) out.push_back(i);
  return out;
}

namespace {

SoundLabel parse_label(const nlohmann::json& j) {
  SoundLabel l;
  l.category = j.at("category").get<int>();
  l.material = j.at("material_index").get<int>();
  for (int k = 0; k < 2; ++k) {
    l.ego[k] = j.at("egocentric_position").at(k).get<float>();
    l.world[k] = j.at("global_position").at(k).get<float>();
  }
  l.agent = {j.at("agent").at("x").get<double>(), j.at("agent").at("y").get<double>(), j.at("agent").at("yaw").get<double>()};
  l.split = j.at("split").get<std::string>();
  l.family = j.at("room").at("family").get<std::string>();
  l.room = j.at("room").at("id").get<std::string>();
  l.wav = j.at("wav").get<std::string>();
  if (l.category < 0 || l.category >= kNumCategories || l.material < 0 || l.material >= kNumMaterials)
    throw std::runtime_error("category or material index out of range");
  return l;
}

// Labels in index order (the generator appends lines in completion order).
std::vector<SoundLabel> read_labels(const std::string& index_file) {
  std::ifstream in(index_file);
  if (!in) throw std::runtime_error(index_file + ": cannot read (is this a `dafctl dataset` directory?)");
  std::vector<std::pair<std::size_t, SoundLabel>> rows;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      rows.emplace_back(j.at("index").get<std::size_t>(), parse_label(j));
    } catch (const std::exception& e) {
      throw std::runtime_error(index_file + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  if (rows.empty()) throw std::runtime_error(index_file + ": no instances");
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SoundLabel> labels;
  for (auto& r : rows) labels.push_back(std::move(r.second));
  return labels;
}

nlohmann::json cache_key(const InputSpec& spec, const std::string& index_file, std::size_t count) {
  return {{"input", spec.describe()}, {"count", count}, {"index_bytes", fs::file_size(index_file)}};
}

bool load_cache(SoundDataset& d, const nlohmann::json& key) {
  const std::string dir = d.dir + "/cache";
  std::ifstream meta(dir + "/meta.json");
  if (!meta) return false;
  try {
    if (nlohmann::json::parse(meta) != key) return false;
    d.spec_data = io::read_npy(dir + "/spec.npy").data;
    d.xcorr_data = io::read_npy(dir + "/xcorr.npy").data;
    d.psd_data = io::read_npy(dir + "/psd.npy").data;
  } catch (const std::exception&) {
    return false;  // unreadable cache: rebuild it
  }
  const std::size_t n = d.size();
  return d.spec_data.size() == n * static_cast<std::size_t>(d.spec.spec_size()) &&
         d.xcorr_data.size() == n * static_cast<std::size_t>(d.spec.xcorr_size()) &&
         d.psd_data.size() == n * static_cast<std::size_t>(d.spec.spectra_size());
}

void compute_inputs(SoundDataset& d, int threads, const LoadProgress& progress) {
  const std::size_t n = d.size(), ss = static_cast<std::size_t>(d.spec.spec_size()),
                    xs = static_cast<std::size_t>(d.spec.xcorr_size()), ps = static_cast<std::size_t>(d.spec.spectra_size());
  d.spec_data.resize(n * ss);
  d.xcorr_data.resize(n * xs);
  d.psd_data.resize(n * ps);
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex m;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      const std::string wav = d.dir + "/" + d.labels[i].wav;
      try {
        const auto clip = audio::read_wav(wav);
        check_clip(clip, ClipLimits{});
        const auto in = make_sound_input(clip, d.spec);
        std::copy(in.spec.begin(), in.spec.end(), d.spec_data.begin() + static_cast<long>(i * ss));
        std::copy(in.xcorr.begin(), in.xcorr.end(), d.xcorr_data.begin() + static_cast<long>(i * xs));
        std::copy(in.psd.begin(), in.psd.end(), d.psd_data.begin() + static_cast<long>(i * ps));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::make_exception_ptr(std::runtime_error(wav + ": " + e.what()));
        next = n;
      }
      const std::size_t k = ++done;
      if (progress && (k % 64 == 0 || k == n)) {
        std::lock_guard<std::mutex> lock(m);
        progress(k, n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void save_cache(const SoundDataset& d, const nlohmann::json& key) {
  const std::string dir = d.dir + "/cache";
  fs::create_directories(dir);
  const std::size_t n = d.size();
  io::write_npy(dir + "/spec.npy", {{n, 2, static_cast<std::size_t>(d.spec.bands), static_cast<std::size_t>(d.spec.frames)}, d.spec_data});
  io::write_npy(dir + "/xcorr.npy", {{n, static_cast<std::size_t>(d.spec.xcorr_size())}, d.xcorr_data});
  io::write_npy(dir + "/psd.npy", {{n, static_cast<std::size_t>(d.spec.spectra_size() / 129), 129}, d.psd_data});
  io::write_file_atomically(dir + "/meta.json", key.dump(2) + "\n");  // last: it vouches for the arrays
}

}  // namespace

SoundDataset load_sound_dataset(const std::string& dir, const InputSpec& spec, int threads, const LoadProgress& progress) {
  SoundDataset d;
  d.dir = dir;
  d.spec = spec;
  const std::string index_file = dir + "/index.jsonl";
  d.labels = read_labels(index_file);
  const auto key = cache_key(spec, index_file, d.size());
  if (load_cache(d, key)) return d;
  compute_inputs(d, threads, progress);
  try {
    save_cache(d, key);
  } catch (const std::exception&) {
    // A read-only dataset still loads; it is just computed again next time.
  }
  return d;
}

}  // namespace daf::model
