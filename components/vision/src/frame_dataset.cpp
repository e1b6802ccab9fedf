#include "daf/vision/frame_dataset.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "daf/audio/atomic_file.hpp"
#include "daf/runtime/config.hpp"
#include "daf/sim/agent_body.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/episode_config.hpp"
#include "daf/sim/rgbd_renderer.hpp"

namespace daf::vision {

namespace fs = std::filesystem;

FrameDatasetConfig FrameDatasetConfig::load(const std::string& yaml_file, const std::string& sim_config_dir) {
  const auto c = runtime::Config::load_file(yaml_file);
  c.require_only({"families", "counts", "seed", "camera", "aimed_share"});
  FrameDatasetConfig f;
  f.source = yaml_file;
  f.sim_config_dir = sim_config_dir;
  f.families = c.get_or<std::vector<std::string>>("families", f.families);
  if (c.has("counts")) {
    f.counts.clear();
    const auto counts = c.child("counts");
    for (const auto& split : counts.keys()) f.counts[split] = counts.get<std::size_t>(split);
  }
  f.seed = c.get_or<std::uint64_t>("seed", f.seed);
  f.aimed_share = c.get_or<double>("aimed_share", f.aimed_share);
  f.camera = sim::camera_from(c.child_or_empty("camera"));
  return f;
}

namespace {

std::string stem(const std::string& dir, const std::string& split, std::size_t k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return dir + "/" + split + "/" + buf;
}

bool complete(const std::string& s) {
  return fs::exists(s + "_rgb.png") && fs::exists(s + "_depth.png") && fs::exists(s + "_label.png");
}

void write_png(const std::string& path, const cv::Mat& m) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", m, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw std::runtime_error(path + ": cannot encode");
  audio::write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

// A pose to look from: aimed at an object or random, free for the body.
sim::AgentPose view_pose(const sim::Scene& scene, const std::vector<sim::RenderObject>& objects, bool aimed, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (aimed) {
      const auto& o = objects[std::uniform_int_distribution<std::size_t>(0, objects.size() - 1)(rng)];
      const double d = 0.5 + 2.5 * u(rng), bearing = 2 * M_PI * u(rng);
      const Eigen::Vector2d p = o.position + d * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      if (!sim::position_free(scene, p, 0.2)) continue;
      const Eigen::Vector2d to = o.position - p;
      return {p.x(), p.y(), sim::wrap_angle(std::atan2(to.y(), to.x()) + 0.6 * (u(rng) - 0.5))};
    }
    const Eigen::Vector2d p(scene.room.size.x() * u(rng), scene.room.size.y() * u(rng));
    if (sim::position_free(scene, p, 0.2)) return {p.x(), p.y(), 2 * M_PI * u(rng) - M_PI};
  }
  throw std::runtime_error(scene.id + ": no free pose to look from");
}

}  // namespace

std::size_t generate_frames(const FrameDatasetConfig& config, const std::string& out, int jobs, FrameProgress& progress,
                            const std::function<void()>& report) {
  config.camera.validate();
  const auto world = sim::EpisodeWorld::load(config.sim_config_dir, config.families);
  struct Item {
    std::string split;
    std::size_t k;
  };
  std::vector<Item> todo;
  progress.total = 0;
  for (const auto& [split, n] : config.counts) {
    for (const auto& f : world.families) f.split_instances(split);  // unknown split: ConfigError now
    fs::create_directories(out + "/" + split);
    for (std::size_t k = 0; k < n; ++k) {
      ++progress.total;
      if (!complete(stem(out, split, k))) todo.push_back({split, k});
    }
  }
  progress.already = progress.total - todo.size();
  nlohmann::json made = {{"families", config.families}, {"counts", config.counts}, {"seed", config.seed},
                         {"aimed_share", config.aimed_share}, {"config", config.source},
                         {"camera", {{"width", config.camera.width}, {"height", config.camera.height},
                                     {"fov_deg", config.camera.horizontal_fov * 180 / M_PI},
                                     {"mount_height", config.camera.mount_height}, {"tilt_deg", config.camera.tilt * 180 / M_PI}}}};
  audio::write_file_atomically(out + "/frames.json", made.dump(2) + "\n");
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < todo.size();) {
      try {
        const auto& it = todo[i];
        std::mt19937_64 rng(sim::stable_seed("frames:" + it.split + ":" + std::to_string(config.seed), it.k));
        const auto& family = world.families[std::uniform_int_distribution<std::size_t>(0, world.families.size() - 1)(rng)];
        const auto rooms = family.split_instances(it.split);
        const auto scene = sim::make_scene(family, rooms[std::uniform_int_distribution<std::size_t>(0, rooms.size() - 1)(rng)]);
        const auto trial = sim::sample_trial(scene, world.catalog, rng());
        const auto objects = sim::trial_objects(trial);
        const sim::RgbdRenderer renderer(scene, objects, sim::scene_look(scene));
        const bool aimed = std::uniform_real_distribution<double>(0, 1)(rng) < config.aimed_share;
        const auto pose = view_pose(scene, objects, aimed, rng);
        const auto img = renderer.render(config.camera, sim::camera_pose(config.camera, pose));
        const int w = img.width, h = img.height;
        cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data())), bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        cv::Mat depth(h, w, CV_16U);
        for (int p = 0; p < w * h; ++p)
          depth.at<std::uint16_t>(p) = static_cast<std::uint16_t>(std::min(65535.0f, std::round(img.depth[static_cast<std::size_t>(p)] * 1000.0f)));
        const cv::Mat labels(h, w, CV_8U, const_cast<std::uint8_t*>(img.category.data()));
        const auto s = stem(out, it.split, it.k);
        write_png(s + "_depth.png", depth);
        write_png(s + "_label.png", labels);
        write_png(s + "_rgb.png", bgr);
        ++progress.done;
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = todo.size();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  std::atomic<bool> running{true};
  std::thread reporter;
  if (report)
    reporter = std::thread([&] {
      while (running) {
        report();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  for (auto& t : threads) t.join();
  running = false;
  if (reporter.joinable()) reporter.join();
  if (report) report();
  if (failure) std::rethrow_exception(failure);
  return progress.done;
}

FrameSet load_frames(const std::string& dir, const std::string& split) {
  FrameSet f;
  for (std::size_t k = 0;; ++k) {
    const auto s = stem(dir, split, k);
    if (!complete(s)) break;
    const cv::Mat bgr = cv::imread(s + "_rgb.png", cv::IMREAD_COLOR), depth = cv::imread(s + "_depth.png", cv::IMREAD_UNCHANGED),
                  labels = cv::imread(s + "_label.png", cv::IMREAD_UNCHANGED);
    if (bgr.empty() || depth.empty() || labels.empty() || depth.type() != CV_16U || labels.type() != CV_8U)
      throw std::runtime_error(s + "_*.png: unreadable or of the wrong type");
    if (f.count == 0) {
      f.width = bgr.cols;
      f.height = bgr.rows;
    }
    if (bgr.cols != f.width || bgr.rows != f.height || depth.size() != bgr.size() || labels.size() != bgr.size())
      throw std::runtime_error(s + "_*.png: size differs from the split's first frame");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    f.rgb.insert(f.rgb.end(), rgb.data, rgb.data + rgb.total() * 3);
    f.labels.insert(f.labels.end(), labels.data, labels.data + labels.total());
    for (int p = 0; p < f.width * f.height; ++p) f.depth.push_back(depth.at<std::uint16_t>(p) * 0.001f);
    ++f.count;
  }
  if (f.count == 0) throw std::runtime_error(dir + "/" + split + ": no frames (run dafctl frames first)");
  return f;
}

}  // namespace daf::vision
