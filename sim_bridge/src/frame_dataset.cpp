#include "daf/sim/frame_dataset.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "daf/io/atomic_file.hpp"
#include "daf/formats/frame_files.hpp"
#include "daf/config/config.hpp"
#include "daf/sim/agent_body.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/episode_config.hpp"
#include "daf/sim/parallel_jobs.hpp"
#include "daf/sim/rgbd_renderer.hpp"

namespace daf::sim {

namespace fs = std::filesystem;

FrameDatasetConfig FrameDatasetConfig::load(const std::string& yaml_file, const std::string& sim_config_dir) {
  const auto c = config::Config::load_file(yaml_file);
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
  f.camera = camera_from(c.child_or_empty("camera"));
  return f;
}

namespace {

void write_png(const std::string& path, const cv::Mat& m) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", m, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw std::runtime_error(path + ": cannot encode");
  io::write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

// A pose to look from: aimed at an object or random, free for the body.
AgentPose view_pose(const Scene& scene, const std::vector<RenderObject>& objects, bool aimed, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (aimed) {
      const auto& o = objects[std::uniform_int_distribution<std::size_t>(0, objects.size() - 1)(rng)];
      const double d = 0.5 + 2.5 * u(rng), bearing = 2 * M_PI * u(rng);
      const Eigen::Vector2d p = o.position + d * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      if (!position_free(scene, p, 0.2)) continue;
      const Eigen::Vector2d to = o.position - p;
      return {p.x(), p.y(), wrap_angle(std::atan2(to.y(), to.x()) + 0.6 * (u(rng) - 0.5))};
    }
    const Eigen::Vector2d p(scene.room.size.x() * u(rng), scene.room.size.y() * u(rng));
    if (position_free(scene, p, 0.2)) return {p.x(), p.y(), 2 * M_PI * u(rng) - M_PI};
  }
  throw std::runtime_error(scene.id + ": no free pose to look from");
}

}  // namespace

std::size_t generate_frames(const FrameDatasetConfig& config, const std::string& out, int jobs, FrameProgress& progress,
                            const std::function<void()>& report) {
  config.camera.validate();
  const auto world = EpisodeWorld::load(config.sim_config_dir, config.families);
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
      if (!formats::frame_complete(formats::frame_stem(out, split, k))) todo.push_back({split, k});
    }
  }
  progress.already = progress.total - todo.size();
  nlohmann::json made = {{"families", config.families}, {"counts", config.counts}, {"seed", config.seed},
                         {"aimed_share", config.aimed_share}, {"config", config.source},
                         {"camera", {{"width", config.camera.width}, {"height", config.camera.height},
                                     {"fov_deg", config.camera.horizontal_fov * 180 / M_PI},
                                     {"mount_height", config.camera.mount_height}, {"tilt_deg", config.camera.tilt * 180 / M_PI}}}};
  io::write_file_atomically(out + "/frames.json", made.dump(2) + "\n");
  run_parallel(
      todo.size(), jobs,
      [&] {
        return std::function<void(std::size_t)>([&](std::size_t i) {
          const auto& it = todo[i];
          std::mt19937_64 rng(stable_seed("frames:" + it.split + ":" + std::to_string(config.seed), it.k));
          const auto& family = world.families[std::uniform_int_distribution<std::size_t>(0, world.families.size() - 1)(rng)];
          const auto rooms = family.split_instances(it.split);
          const auto scene = make_scene(family, rooms[std::uniform_int_distribution<std::size_t>(0, rooms.size() - 1)(rng)]);
          const auto trial = sample_trial(scene, world.catalog, rng());
          const auto objects = trial_objects(trial);
          const RgbdRenderer renderer(scene, objects, scene_look(scene));
          const bool aimed = std::uniform_real_distribution<double>(0, 1)(rng) < config.aimed_share;
          const auto pose = view_pose(scene, objects, aimed, rng);
          const auto img = renderer.render(config.camera, camera_pose(config.camera, pose));
          const int w = img.width, h = img.height;
          cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data())), bgr;
          cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
          cv::Mat depth(h, w, CV_16U);
          for (int p = 0; p < w * h; ++p)
            depth.at<std::uint16_t>(p) = static_cast<std::uint16_t>(std::min(65535.0f, std::round(img.depth[static_cast<std::size_t>(p)] * 1000.0f)));
          const cv::Mat labels(h, w, CV_8U, const_cast<std::uint8_t*>(img.category.data()));
          const auto s = formats::frame_stem(out, it.split, it.k);
          write_png(s + "_depth.png", depth);
          write_png(s + "_label.png", labels);
          write_png(s + "_rgb.png", bgr);
          ++progress.done;
        });
      },
      report);
  return progress.done;
}

}  // namespace daf::sim
