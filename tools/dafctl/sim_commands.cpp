// `dafctl sim ...` (rir, impact, serve, view, shapes) and `dafctl dataset`:
// the embedded simulator's offline commands.
#include "command_family.hpp"

#include "arg_lists.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "daf/io/atomic_file.hpp"
#include "daf/audio/wav.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/sim/binaural_rir.hpp"
#include "daf/sim/rt60.hpp"
#include "daf/sim/dataset.hpp"
#include "daf/sim/scene.hpp"
#include "evaluation.hpp"
#include "progress_bar.hpp"

#include <thread>
#include "daf/sim/trial.hpp"
#include "daf/sim/episode_config.hpp"
#include "daf/sim/rgbd_renderer.hpp"
#include "sim_bridge_node.hpp"

#include <fstream>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace daf::dafctl {
namespace {

namespace fs = std::filesystem;

using config::ConfigError;

struct RirArgs {
  std::string room, absorption, materials, source, listener, out, sofa = sim::kDefaultSofaFile;
  bool binaural = false, no_tail = false;
  int order = 3;
  unsigned long long seed = 1;
  double duration = 0;
};

int run_rir(const RirArgs& a) {
  const auto size = comma_numbers(a.room, "--room", 3);
  const Eigen::Vector3d dims(size[0], size[1], size[2]);
  if (a.absorption.empty() == a.materials.empty())
    throw ConfigError("give exactly one of --absorption A and --materials FLOOR,WALLS,CEILING");
  sim::ShoeboxRoom room;
  if (!a.absorption.empty()) {
    const double alpha = comma_numbers(a.absorption, "--absorption", 1)[0];
    if (alpha < 0 || alpha > 1) throw ConfigError("--absorption " + a.absorption + ": must be in [0, 1]");
    room = sim::ShoeboxRoom::uniform_absorption(dims, alpha);
  } else {
    const auto m = comma_names(a.materials, "--materials", 3);
    room = sim::ShoeboxRoom::from_materials(dims, m[0], m[1], m[2]);
  }
  const auto s = comma_numbers(a.source, "--source", 3);
  const auto l = comma_numbers(a.listener, "--listener", 3, 4);
  const double yaw = l.size() == 4 ? l[3] * M_PI / 180 : 0.0;
  if (a.order < 0 || a.order > 150) throw ConfigError("--order " + std::to_string(a.order) + ": must be in 0..150");
  sim::RirOptions o;
  o.order = a.order;
  o.late_tail = !a.no_tail;
  o.seed = a.seed;
  o.duration_s = a.duration;
  const Eigen::Vector3d src(s[0], s[1], s[2]), lis(l[0], l[1], l[2]);
  audio::Audio out;
  out.sample_rate = static_cast<int>(o.sample_rate);
  if (a.binaural) {
    const sim::Hrtf hrtf(a.sofa, o.sample_rate);
    const auto h = sim::binaural_room_impulse_response(room, src, lis, yaw, hrtf, o);
    out.channels = 2;
    out.samples.resize(2 * h.left.size());
    for (std::size_t i = 0; i < h.left.size(); ++i) {
      out.samples[2 * i] = static_cast<float>(h.left[i]);
      out.samples[2 * i + 1] = static_cast<float>(h.right[i]);
    }
  } else {
    const auto h = sim::room_impulse_response(room, src, lis, o);
    out.channels = 1;
    out.samples.assign(h.begin(), h.end());
  }
  audio::write_wav(a.out, out);
  const auto t60 = sim::eyring_rt60(room);
  std::cout << a.out << ": " << out.frames() << " samples x " << out.channels << " channel"
            << (out.channels > 1 ? "s" : "") << " at " << out.sample_rate << " Hz; Eyring T60 500 Hz " << t60[2]
            << " s, 1 kHz " << t60[3] << " s, 2 kHz " << t60[4] << " s\n";
  return 0;
}

struct ImpactArgs {
  std::string family, out, meta, config_dir = DAF_SIM_CONFIG_DIR, sofa = sim::kDefaultSofaFile;
  unsigned long long seed = 1;
  int room = -1;
};

void write_text(const std::string& path, const std::string& text) { io::write_file_atomically(path, text); }

int run_impact(const ImpactArgs& a) {
  if (a.family != "kitchen" && a.family != "study")
    throw ConfigError("--family " + a.family + ": expected kitchen or study");
  const auto family = sim::RoomFamily::load(a.config_dir + "/" + a.family + ".yaml");
  const auto catalog = sim::ObjectCatalog::load(a.config_dir + "/objects.yaml");
  const int index = a.room >= 0 ? a.room : static_cast<int>(a.seed % static_cast<unsigned long long>(family.instances));
  if (index >= family.instances)
    throw ConfigError("--room " + std::to_string(a.room) + ": the " + a.family + " family has rooms 0.." +
                      std::to_string(family.instances - 1));
  const auto scene = sim::make_scene(family, index);
  const auto trial = sim::sample_trial(scene, catalog, a.seed);
  const sim::Hrtf hrtf(a.sofa);
  const auto sound = sim::render_trial_sound(trial, scene, catalog, hrtf);
  const auto meta = sim::trial_metadata(trial, scene, catalog, sound);
  audio::Audio wav{sound.sample_rate, 2, sound.interleaved};
  audio::write_wav(a.out, wav);
  if (!a.meta.empty()) write_text(a.meta, meta.dump(2) + "\n");
  std::cout << a.out << ": " << meta["category_name"].get<std::string>() << " (" << trial.target.material << ", "
            << trial.target.size << " m, " << trial.target.mass << " kg) in " << scene.id << ", "
            << trial.fall.impacts.size() << " impacts, " << meta["duration_s"].get<double>() << " s; egocentric ("
            << meta["egocentric_position"][0].get<double>() << ", " << meta["egocentric_position"][1].get<double>() << ") m\n";
  return 0;
}

struct DatasetArgs {
  std::string config, out, split, shard, sim_config_dir = DAF_SIM_CONFIG_DIR;
  std::size_t count = 0;
  unsigned long long seed = 0;
  bool seed_given = false;
  int jobs = 0;
};

int run_dataset(const DatasetArgs& a) {
  auto cfg = sim::DatasetConfig::load(a.config, a.sim_config_dir);
  if (a.count > 0) cfg.count = a.count;
  if (a.seed_given) cfg.seed = a.seed;
  cfg.split = a.split;
  if (!a.shard.empty()) cfg.shard = sim::Shard::parse(a.shard);
  if (!a.split.empty() && a.split != "train" && a.split != "val" && a.split != "test")
    throw ConfigError("--split " + a.split + ": expected train, val or test");
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sim::DatasetProgress progress;
  std::unique_ptr<ProgressBar> bar;
  std::mutex bar_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  const auto made = sim::generate_dataset(cfg, a.out, jobs, progress, [&] {
    std::lock_guard<std::mutex> lock(bar_mutex);
    if (!bar) bar = std::make_unique<ProgressBar>("dataset", progress.total, progress.already);
    bar->update(progress.done, progress.already + progress.done == progress.total);
  });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The manifest says how the data was made.
  const nlohmann::json manifest = {{"config", a.config}, {"families", cfg.families}, {"rooms", cfg.all_rooms ? "all" : "split"},
                                   {"count", cfg.count}, {"seed", cfg.seed}, {"split", cfg.split.empty() ? "mixed 6:1:1" : cfg.split},
                                   {"sim_config_dir", cfg.sim_config_dir}, {"generated_this_run", made},
                                   {"seconds_this_run", secs}, {"jobs", jobs}, {"shard", cfg.shard.str()}};
  write_text(a.out + "/manifest.json", manifest.dump(2) + "\n");
  std::cout << a.out << ": " << progress.already + made << " instances" << (cfg.shard.whole() ? "" : " of shard " + cfg.shard.str()) << " (" << made << " made in " << secs << " s with "
            << jobs << " threads, " << progress.already << " already there)\n";
  return 0;
}

struct MergeArgs {
  std::string out;
  std::vector<std::string> parts;
};

// A dataset's shards (DIR/dataset.json) or an evaluation's parts (DIR/evaluation.json).
int run_merge(const MergeArgs& a) {
  if (a.parts.empty()) throw ConfigError("merge: no parts given");
  const auto t0 = std::chrono::steady_clock::now();
  if (fs::exists(a.parts[0] + "/evaluation.json")) {
    const auto result = merge_evaluations(a.parts, a.out);
    print_tables(result);
    std::cout << "\n" << a.out << ": an evaluation merged from " << a.parts.size() << " parts\n";
    return 0;
  }
  if (!fs::exists(a.parts[0] + "/dataset.json"))
    throw ConfigError(a.parts[0] + ": neither a dataset shard (dataset.json) nor an evaluation part (evaluation.json)");
  const auto n = sim::merge_datasets(a.parts, a.out);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json manifest = {{"merged_from", a.parts}, {"count", n}, {"seconds", secs}};
  write_text(a.out + "/manifest.json", manifest.dump(2) + "\n");
  std::cout << a.out << ": " << n << " instances merged from " << a.parts.size() << " shards in " << secs << " s\n";
  return 0;
}

struct ServeArgs {
  std::string config;
  std::size_t episodes = 0;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::string records;
  std::vector<std::string> sets, remaps;  // passed to the component as --set KEY=VALUE, --remap ROLE=TOPIC
};

int run_serve(const ServeArgs& a) {
  std::vector<std::string> args{"dafctl sim serve", "--config", a.config};
  if (a.episodes) args.insert(args.end(), {"--set", "episodes=" + std::to_string(a.episodes)});
  if (a.seed_given) args.insert(args.end(), {"--set", "seed=" + std::to_string(a.seed)});
  if (!a.records.empty()) args.insert(args.end(), {"--set", "records=" + a.records});
  for (const auto& kv : a.sets) args.insert(args.end(), {"--set", kv});
  for (const auto& r : a.remaps) args.insert(args.end(), {"--remap", r});
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  return runtime::run_component<sim_bridge::SimBridge>(static_cast<int>(args.size()), argv.data());
}

struct ViewArgs {
  std::string config;
  std::uint64_t seed = 1;
  std::size_t index = 0;
  std::string actions;  // before the view: f, l, r letters
  std::string out;
};

// A colour per label: background dark grey, furniture brown, categories spread over the hues.
cv::Vec3b label_colour(int label) {
  if (label == sim::kLabelBackground) return {60, 60, 60};
  if (label == sim::kLabelFurniture) return {40, 90, 140};
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((label - sim::kLabelFirstCategory) * 179 / sim::kNumCategories, 255, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

int run_view(const ViewArgs& a) {
  const auto cfg = config::Config::load_file(a.config);
  const auto ec = sim::episode_config_from(cfg);
  const auto world = sim::EpisodeWorld::load(cfg.get_or<std::string>("sim_config_dir", DAF_SIM_CONFIG_DIR), ec.families);
  sim::Episode ep(world, ec, a.seed, a.index);
  const std::string letters = "flrud";  // forward, left, right, torso up, torso down
  const sim::Action by_letter[] = {sim::Action::MoveForward, sim::Action::TurnLeft, sim::Action::TurnRight, sim::Action::TorsoUp,
                                   sim::Action::TorsoDown};
  for (char c : a.actions) {
    const auto at = letters.find(c);
    if (at == std::string::npos)
      throw ConfigError("--actions " + a.actions + ": use the letters f (forward), l (left), r (right), u (torso up), d (torso down)");
    ep.act(by_letter[at]);
  }
  std::filesystem::create_directories(a.out);
  const auto& v = ep.view();
  cv::Mat rgb(v.height, v.width, CV_8UC3, const_cast<std::uint8_t*>(v.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat depth(v.height, v.width, CV_32F, const_cast<float*>(v.depth.data())), depth8, depth_colour;
  depth.convertTo(depth8, CV_8U, 255.0 / 10.0);  // 0..10 m
  cv::applyColorMap(depth8, depth_colour, cv::COLORMAP_VIRIDIS);
  cv::Mat labels(v.height, v.width, CV_8UC3);
  for (int r = 0; r < v.height; ++r)
    for (int c = 0; c < v.width; ++c) {
      const auto i = static_cast<std::size_t>(r * v.width + c);
      labels.at<cv::Vec3b>(r, c) = v.instance[i] == sim::kInstanceTarget ? cv::Vec3b(255, 255, 255) : label_colour(v.category[i]);
    }
  if (!cv::imwrite(a.out + "/rgb.png", bgr) || !cv::imwrite(a.out + "/depth.png", depth_colour) || !cv::imwrite(a.out + "/labels.png", labels))
    throw ConfigError(a.out + ": cannot write the PNG files");
  write_text(a.out + "/episode.json", ep.record().dump(2) + "\n");
  std::cout << a.out << ": rgb.png, depth.png (0..10 m), labels.png (target white), episode.json; "
            << ep.scene().id << ", target " << world.catalog.categories[static_cast<std::size_t>(ep.target().category)].name
            << " with " << v.count(sim::kInstanceTarget) << " pixels in view at " << sim::target_distance(ep.pose(), ep.target())
            << " m, camera " << ep.camera_height() << " m above the floor\n";
  return 0;
}

struct ShapesArgs {
  std::string config_dir = DAF_SIM_CONFIG_DIR;
  std::uint64_t seed = 1;
  int per_category = 4;
  int tile = 96;
  std::string out;
};

// A camera at `distance` from `target`, `elevation` above the floor plane,
// from the direction `azimuth` (world frame).
sim::CameraPose looking_at(const Eigen::Vector3d& target, double distance, double elevation, double azimuth) {
  sim::CameraPose p;
  const Eigen::Vector3d from(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  p.position = target + distance * from;
  const Eigen::Vector3d forward = -from, left = Eigen::Vector3d::UnitZ().cross(forward).normalized();
  p.rotation.col(0) = forward;
  p.rotation.col(1) = left;
  p.rotation.col(2) = forward.cross(left);
  return p;
}

// A gallery of the catalog's shapes: per category, `per_category` instances
// drawn as trials draw them (material, size, shape), each alone on a grey
// floor, seen from 35 degrees above, framed to one and a half times its size.
int run_shapes(const ShapesArgs& a) {
  if (a.per_category < 1 || a.per_category > 12) throw ConfigError("--per-category must be 1..12, got " + std::to_string(a.per_category));
  if (a.tile < 32 || a.tile > 512) throw ConfigError("--tile must be 32..512 pixels, got " + std::to_string(a.tile));
  const auto catalog = sim::ObjectCatalog::load(a.config_dir + "/objects.yaml");
  const int groups = 3, cols = groups * a.per_category, rows = (sim::kNumCategories + groups - 1) / groups;
  cv::Mat gallery(rows * a.tile, cols * a.tile, CV_8UC3, cv::Scalar(255, 255, 255));
  sim::Scene scene;
  scene.id = "gallery";
  scene.room.size = {6, 6, 3};
  sim::SceneLook look;
  look.lighting.light = {2.6f, 1.6f, 2.8f};
  sim::CameraModel cam;
  cam.width = cam.height = a.tile;
  cam.horizontal_fov = 40.0 * M_PI / 180.0;
  for (int c = 0; c < sim::kNumCategories; ++c) {
    std::mt19937_64 rng(sim::stable_seed("gallery", a.seed * 100 + static_cast<std::uint64_t>(c)));
    for (int k = 0; k < a.per_category; ++k) {
      const auto o = catalog.sample(c, rng);
      sim::RenderObject r;
      r.category = c;
      r.shape = o.shape;
      r.extent = o.extent;
      r.position = {3, 3};
      r.yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
      r.look = sim::object_look(o.material, rng);
      const sim::RgbdRenderer renderer(scene, {r}, look);
      const auto pose = looking_at(r.centre(), 0.75 * o.size / std::tan(0.5 * cam.horizontal_fov), 35.0 * M_PI / 180.0, -2.4);
      const auto v = renderer.render(cam, pose);
      cv::Mat rgb(v.height, v.width, CV_8UC3, const_cast<std::uint8_t*>(v.rgb.data())), bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      const int row = c / groups, col = (c % groups) * a.per_category + k;
      bgr.copyTo(gallery(cv::Rect(col * a.tile, row * a.tile, a.tile, a.tile)));
    }
    const int row = c / groups, col = (c % groups) * a.per_category;
    cv::putText(gallery, catalog.categories[static_cast<std::size_t>(c)].name, {col * a.tile + 3, row * a.tile + 12},
                cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  for (int g = 1; g < groups; ++g)
    cv::line(gallery, {g * a.per_category * a.tile, 0}, {g * a.per_category * a.tile, gallery.rows}, cv::Scalar(255, 255, 255), 2);
  if (!cv::imwrite(a.out, gallery)) throw ConfigError(a.out + ": cannot write the PNG file");
  std::cout << a.out << ": " << sim::kNumCategories << " categories x " << a.per_category << " instances\n";
  // Masses as trials draw them (every material of the category), 200 each.
  std::cout << "category               mass g: p10   median      p90   parts  triangles\n";
  for (int c = 0; c < sim::kNumCategories; ++c) {
    std::mt19937_64 rng(sim::stable_seed("gallery-mass", a.seed * 100 + static_cast<std::uint64_t>(c)));
    std::vector<double> grams;
    std::size_t parts = 0, triangles = 0;
    for (int k = 0; k < 200; ++k) {
      const auto o = catalog.sample(c, rng);
      grams.push_back(1000 * o.mass);
      parts += o.shape->parts.size();
      for (const auto& p : o.shape->parts) triangles += p.mesh.triangles.size();
    }
    std::sort(grams.begin(), grams.end());
    char line[160];
    std::snprintf(line, sizeof line, "%-22s %12.1f %8.1f %8.1f %7.1f %10.0f\n", catalog.categories[static_cast<std::size_t>(c)].name.c_str(),
                  grams[20], grams[100], grams[180], static_cast<double>(parts) / 200, static_cast<double>(triangles) / 200);
    std::cout << line;
  }
  return 0;
}

// Library errors of these commands are bad input: exit code 2 with their message.
template <class F>
std::function<int()> as_command(F f) {
  return [f] {
    try {
      return f();
    } catch (const sim::AcousticsError& e) {
      throw ConfigError(e.what());
    } catch (const io::IoError& e) {  // audio::AudioError too
      throw ConfigError(e.what());
    }
  };
}

struct SimCommands final : CommandFamily {
  RirArgs a;
  ImpactArgs b;
  ServeArgs sv;
  ViewArgs vw;
  ShapesArgs sh;
  DatasetArgs d;
  MergeArgs m;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* sim = app.add_subcommand("sim", "The embedded simulator's offline commands");
    sim->require_subcommand(1);
    auto* rir = sim->add_subcommand("rir", "Write the impulse response of a shoebox room (mono omni, or binaural)");
    rir->add_option("--room", a.room, "L,W,H in metres")->required();
    rir->add_option("--absorption", a.absorption, "one absorption coefficient for every surface and band");
    rir->add_option("--materials", a.materials, "FLOOR,WALLS,CEILING materials (e.g. ParquetOnConcrete,PlasterSmooth,AcousticCeilingTiles)");
    rir->add_option("--source", a.source, "X,Y,Z in metres")->required();
    rir->add_option("--listener", a.listener, "X,Y,Z[,YAW_DEG]: position and head yaw (counter-clockwise from +x)")->required();
    rir->add_flag("--binaural", a.binaural, "two channels through the measured HRTF (MIT KEMAR)");
    rir->add_option("--sofa", a.sofa, "SOFA HRTF file for --binaural")->capture_default_str();
    rir->add_option("--order", a.order, "image-source reflection order (0..150)")->capture_default_str();
    rir->add_flag("--no-tail", a.no_tail, "image sources only, every one up to --order (no statistical late tail)");
    rir->add_option("--seed", a.seed, "seed of the late tail's noise")->capture_default_str();
    rir->add_option("--duration", a.duration, "seconds (0: 1.2 x the longest T60, at most 3 s)");
    rir->add_option("--out", a.out, "output WAV (float32)")->required();
    rir->callback([this, &action] { action = as_command([this] { return run_rir(a); }); });

    auto* impact = sim->add_subcommand("impact", "Write one trial's fallen-object sound at the agent, and its metadata");
    impact->add_option("--family", b.family, "kitchen | study")->required();
    impact->add_option("--seed", b.seed, "trial seed (also picks the room unless --room)")->required();
    impact->add_option("--room", b.room, "room instance of the family (default: seed mod instances)");
    impact->add_option("--out", b.out, "output WAV (2 channels, float32, 44.1 kHz)")->required();
    impact->add_option("--meta", b.meta, "output JSON: category, material, size, positions, agent pose, room, impacts");
    impact->add_option("--config-dir", b.config_dir, "directory of kitchen.yaml, study.yaml, objects.yaml")->capture_default_str();
    impact->add_option("--sofa", b.sofa, "SOFA HRTF file")->capture_default_str();
    impact->callback([this, &action] { action = as_command([this] { return run_impact(b); }); });

    auto* serve = sim->add_subcommand("serve", "Play scored episodes over DDS in lockstep with any agent (docs/simulator-contract.md)");
    serve->add_option("--config", sv.config, "episode settings (e.g. config/sim/serve.yaml)")->required();
    serve->add_option("--episodes", sv.episodes, "episodes to play (default: the config's)");
    serve->add_option("--seed", sv.seed, "seed of the episodes (default: the config's)")->each([this](const std::string&) { sv.seed_given = true; });
    serve->add_option("--records", sv.records, "append one JSON line per episode here");
    serve->add_option("--set", sv.sets, "a simulator setting KEY=VALUE (config/sim/serve.yaml's keys), repeatable");
    serve->add_option("--remap", sv.remaps, "a topic ROLE=TOPIC, repeatable");
    serve->footer("--domain, --prefix, --transport and --security (before or after 'sim serve') reach the simulator.");
    serve->callback([this, &action] {
      action = as_command([this] { return run_serve(sv); });
    });

    auto* view = sim->add_subcommand("view", "Render an episode's view (RGB, depth, labels) to PNG files");
    view->add_option("--config", vw.config, "episode settings (e.g. config/sim/serve.yaml)")->required();
    view->add_option("--seed", vw.seed, "seed of the episodes")->capture_default_str();
    view->add_option("--index", vw.index, "episode index")->capture_default_str();
    view->add_option("--actions", vw.actions, "actions before the view: letters f (forward), l (left), r (right), u (torso up), d (torso down)");
    view->add_option("--out", vw.out, "output directory")->required();
    view->callback([this, &action] { action = as_command([this] { return run_view(vw); }); });

    auto* shapes = sim->add_subcommand("shapes", "Render a gallery of the object shapes, several instances per category, to a PNG file");
    shapes->add_option("--config-dir", sh.config_dir, "directory of objects.yaml")->capture_default_str();
    shapes->add_option("--seed", sh.seed, "seed of the instances")->capture_default_str();
    shapes->add_option("--per-category", sh.per_category, "instances per category (1..12)")->capture_default_str();
    shapes->add_option("--tile", sh.tile, "pixels per instance (32..512)")->capture_default_str();
    shapes->add_option("--out", sh.out, "output PNG")->required();
    shapes->callback([this, &action] { action = as_command([this] { return run_shapes(sh); }); });

    auto* ds = app.add_subcommand("dataset", "Generate a dataset of trial sounds (parallel, resumable)");
    ds->add_option("--config", d.config, "dataset config (e.g. config/dataset/default.yaml)")->required();
    ds->add_option("--out", d.out, "output directory: index.jsonl, audio/*.wav, manifest.json")->required();
    ds->add_option("--count", d.count, "instances (default: the config's)");
    ds->add_option("--seed", d.seed, "dataset seed (default: the config's)")->each([this](const std::string&) { d.seed_given = true; });
    ds->add_option("--split", d.split, "draw every instance from this split's rooms: train | val | test");
    ds->add_option("--jobs", d.jobs, "threads (default: all cores)");
    ds->add_option("--sim-config-dir", d.sim_config_dir, "directory of the room families and objects")->capture_default_str();
    ds->add_option("--shard", d.shard, "make only part K of N (K in 0..N-1): the instances k with k mod N == K");
    ds->footer("Rerunning with the same --out makes only what is missing; an interrupted run loses nothing it wrote.");
    ds->callback([this, &action] { action = as_command([this] { return run_dataset(d); }); });
    auto* mg = app.add_subcommand("merge", "Join the shards of a dataset (dafctl dataset --shard K/N) or of an evaluation (dafctl eval-nav --shard K/N) into one");
    mg->add_option("--out", m.out, "output directory (new): a dataset's index.jsonl, audio/*.wav, dataset.json, manifest.json; an evaluation's evaluation.json and records")->required();
    mg->add_option("parts", m.parts, "the shards' directories (--out of each), every K of N once")->required();
    mg->callback([this, &action] { action = as_command([this] { return run_merge(m); }); });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(SimCommands, 50)

}  // namespace daf::dafctl
