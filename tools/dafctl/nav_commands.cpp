// `dafctl eval-nav`: the navigation evaluation of the paper's tables IV and
// VI, with the real component processes over DDS.
#include "command_family.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "arg_lists.hpp"
#include "daf/agent/from_messages.hpp"
#include "daf/sim/shard.hpp"
#include "daf/agent/search_policy.hpp"
#include "daf/io/atomic_file.hpp"
#include "daf/runtime/domain_lease.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/messages.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/subscriber.hpp"
#include "dds_flags.hpp"
#include "eval_jobs.hpp"
#include "evaluation.hpp"
#include "launch_file.hpp"
#include "supervisor.hpp"
#include "daf/config/joined.hpp"

namespace daf::dafctl {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

// The first line a component logged at error level: what a stack that ended
// early died of (a mistyped --agent-param, a missing model), so that the
// message names the cause instead of only pointing at the log.
std::string first_error(const std::string& log_path) {
  std::ifstream in(log_path);
  for (std::string line; std::getline(in, line);)
    if (line.find(" error ") != std::string::npos) return line;
  return {};
}

// The Gaussian prior of the modular predictor's belief search: the 2-D
// isotropic Gaussian whose mean error, sigma sqrt(pi / 2), is the predictor's
// mean error on the validation rooms (its manifest's belief fit).
double modular_sigma(const std::string& model_dir) {
  std::ifstream in(model_dir + "/manifest.json");
  try {
    const auto j = nlohmann::json::parse(in);
    return j.at("belief").at("fit").at("point_error_mean_m").at("encoder").at("median").get<double>() / std::sqrt(M_PI / 2);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(model_dir + "/manifest.json: no validation error for the modular belief's Gaussian (" + e.what() +
                      "; run dafctl calibrate)");
  }
}

struct SplitSetup {
  std::string families, split = "test", daf_model, modular_model;
};

// eval-nav's variants and splits (config/eval/variants.yaml, splits.yaml).
struct NavTables {
  std::vector<std::string> variants;                  // in the file's order: the table's
  std::map<std::string, launch::KeyValues> settings;  // the agent's settings of each
  std::map<std::string, SplitSetup> splits;

  // The agent's settings of a variant in a split; each names its decision
  // procedure, so a launch file's default never leaks into a variant.
  launch::KeyValues agent_params(const std::string& variant, const SplitSetup& split) const {
    auto p = settings.at(variant);
    if (std::none_of(p.begin(), p.end(), [](const auto& kv) { return kv.first == "belief_search"; }))
      p.emplace_back("belief_search", "false");
    for (auto& [k, v] : p)
      if (k == "sound_sigma" && v == "modular_validation_error") v = fmt::format("{:.4f}", modular_sigma(split.modular_model));
    return p;
  }
  const SplitSetup& split(const std::string& name) const {
    const auto it = splits.find(name);
    if (it == splits.end()) {
      std::vector<std::string> known;
      for (const auto& [n, s] : splits) known.push_back(n);
      throw ConfigError("--split " + name + ": expected one of " + config::joined(known));
    }
    return it->second;
  }
  void check_variant(const std::string& name) const {
    if (!settings.count(name)) throw ConfigError("--variants: unknown variant '" + name + "' (expected one of " + config::joined(variants) + ")");
  }
};

std::string in_source_tree(const std::string& path) { return path.empty() || path.front() == '/' ? path : DAF_SOURCE_DIR "/" + path; }

NavTables load_nav_tables(const std::string& variants_file, const std::string& splits_file) {
  NavTables t;
  const auto v = config::Config::load_file(variants_file);
  v.require_only({"variants"});
  const auto variants = v.child("variants");
  for (const auto& name : variants.keys()) {
    const auto c = variants.child(name);
    launch::KeyValues p;
    for (const auto& k : c.keys()) p.emplace_back(k, c.get<std::string>(k));
    t.variants.push_back(name);
    t.settings[name] = p;
  }
  const auto s = config::Config::load_file(splits_file);
  s.require_only({"splits"});
  const auto splits = s.child("splits");
  for (const auto& name : splits.keys()) {
    const auto c = splits.child(name);
    c.require_only({"families", "rooms", "daf", "modular"});
    SplitSetup x;
    x.families = "[" + config::joined(c.get<std::vector<std::string>>("families")) + "]";
    x.split = c.get<std::string>("rooms");
    x.daf_model = in_source_tree(c.get<std::string>("daf"));
    x.modular_model = in_source_tree(c.get<std::string>("modular"));
    t.splits[name] = x;
  }
  return t;
}

struct NavArgs {
  std::size_t episodes = 10;
  std::uint64_t seed = 1;
  std::string split = "test", variants = "full", json, figures, out = "results/eval_nav", shard = "0/1";
  std::string launch = DAF_SOURCE_DIR "/config/launch/find_fallen.yaml", segmentation = "model", planner = "astar";
  std::size_t figure_episodes = 3;
  std::size_t jobs = 1;  // stacks side by side (eval_jobs.hpp)
  int threads = 0;       // of the mapper's segmentation and the simulator's render; 0: stack_threads()
  std::vector<std::string> agent_params;  // KEY=VALUE, over the variant's
  std::string variants_file = DAF_SOURCE_DIR "/config/eval/variants.yaml";
  std::string splits_file = DAF_SOURCE_DIR "/config/eval/splits.yaml";
};

void set(launch::ComponentSpec& c, const std::string& key, const std::string& value) {
  for (auto& [k, v] : c.params)
    if (k == key) {
      v = value;
      return;
    }
  c.params.emplace_back(key, value);
}

// The threads each stack's segmentation and render run on: --threads, or
// for one stack the launch file's (0: untouched), for J side by side the
// cores shared out. The image and the maps do not depend on the count
// (tested); on 2 cores two one-thread stacks played 100 episodes 1.12 to
// 1.17 times faster than two two-thread ones (docs/performance.md).
int stack_threads(const NavArgs& a) {
  if (a.threads > 0 || a.jobs == 1) return a.threads;
  return static_cast<int>(std::max<std::size_t>(1, std::thread::hardware_concurrency() / a.jobs));
}

// Where a step's time goes, from the stamps of its messages: the pose of
// step k to the maps of step k (the RGB-D frame's hop, segmentation and
// mapping), the maps to the action (the maps' hop and the decision), the
// action to the pose of step k + 1 (the action's hop, physics and render).
// The first step of an episode (it waits for the sound's inference) is left
// out. Each step's parts in ms (add_live_figures: their medians).
struct StepClock {
  using Key = std::pair<std::uint64_t, std::uint32_t>;  // episode id, step
  std::map<Key, std::int64_t> pose, maps, action;
  static void note(std::map<Key, std::int64_t>& m, std::uint64_t episode, std::uint32_t step, std::int64_t ns) { m.emplace(Key{episode, step}, ns); }

  nlohmann::json samples(const std::set<std::uint64_t>& episodes) const {
    std::vector<double> mapper, agent, sim, whole;
    for (const auto& [key, t_pose] : pose) {
      if (key.second == 0 || !episodes.count(key.first)) continue;
      const auto m = maps.find(key), a = action.find(key), next = pose.find({key.first, key.second + 1});
      if (m == maps.end() || a == action.end() || next == pose.end()) continue;
      mapper.push_back(1e-6 * static_cast<double>(m->second - t_pose));
      agent.push_back(1e-6 * static_cast<double>(a->second - m->second));
      sim.push_back(1e-6 * static_cast<double>(next->second - a->second));
      whole.push_back(1e-6 * static_cast<double>(next->second - t_pose));
    }
    return {{"step_ms", whole}, {"frame_to_maps_ms", mapper}, {"maps_to_action_ms", agent}, {"action_to_next_frame_ms", sim}};
  }
};

// What the figures and the fusion count need, kept from the live topics:
// each episode's last semantic and occupancy maps (only for --figures: two
// 0.2 MB maps a step taken, copied and kept for nothing otherwise), loss map
// and candidates.
struct Watcher {
  std::mutex mutex;
  std::map<std::uint64_t, daf_msgs::SemanticGrid> semantic;
  std::map<std::uint64_t, daf_msgs::OccupancyGrid> occupancy;
  std::map<std::uint64_t, daf_msgs::LossMap> loss;
  std::map<std::uint64_t, daf_msgs::ObjectCandidates> candidates;
  std::map<std::uint64_t, daf_msgs::LossMap> belief_first, belief_last;  // the agent's, by step
  std::unique_ptr<runtime::Node> node;
  std::unique_ptr<runtime::Subscriber<daf_msgs::SemanticGrid>> sem_in;
  std::unique_ptr<runtime::Subscriber<daf_msgs::OccupancyGrid>> occ_in;
  std::unique_ptr<runtime::Subscriber<daf_msgs::LossMap>> loss_in, belief_in;
  std::unique_ptr<runtime::Subscriber<daf_msgs::ObjectCandidates>> cand_in;
  // The step's clock (docs/performance.md): when the simulator sent each
  // step's pose (after its physics and render), the mapper its maps (the
  // candidates, which the agent waits for), the agent its action; the first of each,
  // as a step unanswered is sent again. Stamps are CLOCK_MONOTONIC of one
  // machine: every process of an eval-nav stack runs on it.
  StepClock step_clock;
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_in;
  std::unique_ptr<runtime::Subscriber<daf_msgs::AgentAction>> action_in;
  // Reliable and latched: best effort lost every map of a short first
  // episode on a loaded machine, and a late match still gets the latest.
  Watcher(int domain, const std::string& prefix, bool maps) {
    runtime::NodeOptions o;
    o.name = "eval_nav";
    o.domain_id = domain;
    o.topic_prefix = prefix;
    node = std::make_unique<runtime::Node>(o);
    if (maps) {
      sem_in = node->make_subscriber<daf_msgs::SemanticGrid>("semantic", "latched");
      sem_in->on_message([this](const daf_msgs::SemanticGrid& m) { std::lock_guard<std::mutex> l(mutex); semantic[m.header().episode_id()] = m; });
      occ_in = node->make_subscriber<daf_msgs::OccupancyGrid>("occupancy", "latched");
      occ_in->on_message([this](const daf_msgs::OccupancyGrid& m) { std::lock_guard<std::mutex> l(mutex); occupancy[m.header().episode_id()] = m; });
    }
    loss_in = node->make_subscriber<daf_msgs::LossMap>("loss_map", "latched");
    loss_in->on_message([this](const daf_msgs::LossMap& m) { std::lock_guard<std::mutex> l(mutex); loss[m.header().episode_id()] = m; });
    belief_in = node->make_subscriber<daf_msgs::LossMap>("belief", "latched");
    belief_in->on_message([this](const daf_msgs::LossMap& m) {
      std::lock_guard<std::mutex> l(mutex);
      const auto id = m.header().episode_id();
      if (!belief_first.count(id) || m.header().seq() < belief_first[id].header().seq()) belief_first[id] = m;
      if (!belief_last.count(id) || m.header().seq() >= belief_last[id].header().seq()) belief_last[id] = m;
    });
    cand_in = node->make_subscriber<daf_msgs::ObjectCandidates>("candidates", "latched");
    cand_in->on_message([this](const daf_msgs::ObjectCandidates& m) {
      std::lock_guard<std::mutex> l(mutex);
      candidates[m.header().episode_id()] = m;
      step_clock.note(step_clock.maps, m.header().episode_id(), m.header().seq(), m.header().stamp_ns());
    });
    pose_in = node->make_subscriber<daf_msgs::Pose2D>("pose", "latched");
    pose_in->on_message([this](const daf_msgs::Pose2D& m) {
      std::lock_guard<std::mutex> l(mutex);
      step_clock.note(step_clock.pose, m.header().episode_id(), m.header().seq(), m.header().stamp_ns());
    });
    action_in = node->make_subscriber<daf_msgs::AgentAction>("action", "command");
    action_in->on_message([this](const daf_msgs::AgentAction& m) {
      std::lock_guard<std::mutex> l(mutex);
      step_clock.note(step_clock.action, m.header().episode_id(), m.step(), m.header().stamp_ns());
    });
  }
};

// Fusion over views, measured on episodes (docs/vision.md): of the objects
// seen close (at least kSeenPixels in one view within the record's
// close_view_range), those with a candidate within kMatchRadius on the
// episode's last candidates, and those whose candidate's likeliest category
// is theirs.
constexpr std::size_t kSeenPixels = 50;
constexpr double kMatchRadius = 0.3;  // m

// An episode counts only when the watcher holds the candidates of its last
// view (the step the final action answered): a watcher that matched the
// mapper late, or a last sample still unacknowledged when the stack ended
// (seen on a loaded machine), leaves an episode out, counted as missed.
void count_fusion(const nlohmann::json& rec, Watcher& w, FusionCount& n) {
  std::lock_guard<std::mutex> lock(w.mutex);
  const auto it = w.candidates.find(rec["episode_id"].get<std::uint64_t>());
  const auto last_view = rec["outcome"]["actions"].get<long>() - 1;
  if (it == w.candidates.end() || static_cast<long>(it->second.header().seq()) != last_view) {
    ++n.missed;
    return;
  }
  for (const auto& o : rec.value("objects", nlohmann::json::array())) {
    if (o["close_view_pixels"].get<std::size_t>() < kSeenPixels) continue;
    ++n.seen;
    const Eigen::Vector2d at(o["position"][0].get<double>(), o["position"][1].get<double>());
    const daf_msgs::ObjectCandidate* nearest = nullptr;
    double best = kMatchRadius;
    for (const auto& c : it->second.candidates()) {
      const double d = (Eigen::Vector2d(c.x(), c.y()) - at).norm();
      if (d <= best) best = d, nearest = &c;
    }
    if (!nearest) continue;
    ++n.found;
    n.right += nearest->category() == o["category"].get<int>();
  }
}

// Where the information is lost (docs/agent.md): the agent's first belief
// (belief search) against the truth, per episode (add_live_figures: the medians):
// its mass within 1 m of the target and its mass in cells less probable
// than the target's (0 at the least likely cells, all but the peak's own
// mass at the peak).
nlohmann::json start_belief_samples(const std::vector<nlohmann::json>& records, Watcher& w) {
  nlohmann::json out = nlohmann::json::array();
  std::lock_guard<std::mutex> lock(w.mutex);
  for (const auto& r : records) {
    const auto it = w.belief_first.find(r["episode_id"].get<std::uint64_t>());
    if (it == w.belief_first.end() || !r.contains("target")) continue;
    const auto f = agent::loss_field_of(it->second);
    if (f.probability.empty() || f.probability.size() != f.values.size()) continue;
    const Eigen::Vector2d t(r["target"]["position"][0].get<double>(), r["target"]["position"][1].get<double>());
    out.push_back({{"episode_id", r["episode_id"]}, {"found", r["outcome"]["success"].get<bool>()},
                   {"mass_within_1m", f.mass_within(t, 1.0)}, {"mass_below_target", f.mass_below(t)}});
  }
  return out;
}

// OpenCV's jet colour map as a 1 x 256 lookup row (0 blue, 255 red).
const cv::Mat& jet() {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8U), out;
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::applyColorMap(ramp, out, cv::COLORMAP_JET);
    return out;
  }();
  return lut;
}

// A map panel: every cell of the occupancy grid coloured by `heat` (a value
// in [0, 1] drawn with the jet colour map, 1 red; none: the occupancy's grey).
cv::Mat map_panel(const daf_msgs::OccupancyGrid& occ, int scale, const std::function<std::optional<double>(const Eigen::Vector2d&)>& heat,
                  const std::function<std::optional<cv::Scalar>(std::size_t)>& paint = {}) {
  const int n = static_cast<int>(occ.info().width());
  const double res = occ.info().resolution();
  const Eigen::Vector2d origin(occ.info().origin_x(), occ.info().origin_y());
  cv::Mat img(n * scale, n * scale, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const auto i = static_cast<std::size_t>(r * n + c);
      const std::uint8_t o = occ.cells()[i];
      cv::Scalar colour = o == 255 ? cv::Scalar(40, 40, 40) : o == 100 ? cv::Scalar(0, 0, 0) : cv::Scalar(200, 200, 200);
      if (const auto v = o == 100 ? std::nullopt : heat(origin + res * Eigen::Vector2d(c + 0.5, r + 0.5))) {
        const auto j = jet().at<cv::Vec3b>(0, static_cast<int>(std::lround(255 * std::clamp(*v, 0.0, 1.0))));
        const double dim = o == 255 ? 0.5 : 1.0;  // unknown cells darker
        colour = cv::Scalar(j[0] * dim, j[1] * dim, j[2] * dim);
      }
      if (paint)
        if (const auto p = paint(i)) colour = *p;
      const int y = (n - 1 - r) * scale, x = c * scale;  // north up
      cv::rectangle(img, {x, y}, {x + scale - 1, y + scale - 1}, colour, cv::FILLED);
    }
  return img;
}

// A horizontal jet colour bar with its two ends named, at the panel's foot.
void colour_bar(cv::Mat& img, const std::string& low, const std::string& high, const std::string& title) {
  const int x0 = 10, w = 200, y0 = img.rows - 34;
  cv::rectangle(img, {x0 - 6, y0 - 20}, {x0 + w + 150, img.rows - 2}, cv::Scalar(20, 20, 20), cv::FILLED);
  for (int k = 0; k < w; ++k) {
    const auto j = jet().at<cv::Vec3b>(0, k * 255 / (w - 1));
    cv::line(img, {x0 + k, y0}, {x0 + k, y0 + 12}, cv::Scalar(j[0], j[1], j[2]));
  }
  cv::putText(img, title, {x0, y0 - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  cv::putText(img, low, {x0, y0 + 26}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  cv::putText(img, high, {x0 + w - 8 * static_cast<int>(high.size()), y0 + 26}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
}

// A belief's heat: its probability relative to its most probable cell, on a
// log scale over three decades (1: the peak, 0: a thousandth of it or less).
std::function<std::optional<double>(const Eigen::Vector2d&)> belief_heat(const agent::LossField& f) {
  const double top = f.probability.empty() ? 0.0 : *std::max_element(f.probability.begin(), f.probability.end());
  return [&f, top](const Eigen::Vector2d& p) -> std::optional<double> {
    const auto i = f.cell_at(p);
    if (!i || top <= 0 || f.probability.size() != f.values.size()) return std::nullopt;
    return 1.0 + std::log10(std::max(1e-3, f.probability[*i] / top)) / 3.0;
  };
}

// The paper's figure 5: the agent's belief at its first and last step (belief
// search) or the loss map (the paper's rules), then the semantic map, each
// over the occupancy with the path walked, the start (circle), the claims
// (crosses) and the true object (star).
// False when the watcher saw no occupancy map of the episode (it found the
// mapper's writer only after the episode's maps were replaced).
bool draw_figure(const nlohmann::json& rec, Watcher& w, const std::string& file) {
  const std::uint64_t id = rec["episode_id"];
  std::lock_guard<std::mutex> lock(w.mutex);
  if (!w.occupancy.count(id)) {
    std::fprintf(stderr, "eval-nav: no occupancy map of episode %llu was seen: no figure %s\n",
                 static_cast<unsigned long long>(id), file.c_str());
    return false;
  }
  const auto& occ = w.occupancy[id];
  const int n = static_cast<int>(occ.info().width()), scale = 3;
  const double res = occ.info().resolution();
  const Eigen::Vector2d origin(occ.info().origin_x(), occ.info().origin_y());
  std::vector<cv::Mat> panels;
  std::vector<std::string> titles;
  const auto scale_title = "belief, relative to its peak (log)";
  if (w.belief_first.count(id)) {  // the agent's own belief (belief search), at its first and last step
    const auto first = agent::loss_field_of(w.belief_first[id]), last = agent::loss_field_of(w.belief_last[id]);
    panels.push_back(map_panel(occ, scale, belief_heat(first)));
    colour_bar(panels.back(), "1/1000", "peak", scale_title);
    titles.push_back("agent's belief at step " + std::to_string(w.belief_first[id].header().seq()));
    panels.push_back(map_panel(occ, scale, belief_heat(last)));
    colour_bar(panels.back(), "1/1000", "peak", scale_title);
    titles.push_back("agent's belief at step " + std::to_string(w.belief_last[id].header().seq()) + " (the last)");
  } else if (w.loss.count(id)) {  // the paper's rules: the loss map as its percentile (red: low loss, likely)
    const auto f = agent::loss_field_of(w.loss[id]);
    panels.push_back(map_panel(occ, scale, [&f](const Eigen::Vector2d& p) -> std::optional<double> {
      if (!f.contains(p)) return std::nullopt;
      return 1.0 - f.percentile_at(p);
    }));
    colour_bar(panels.back(), "highest loss", "lowest", "loss map, percentile among its cells");
    titles.push_back("DAF loss map");
  }
  cv::Mat hues(1, kNumCategories, CV_8UC3), hue_bgr;
  for (int k = 0; k < kNumCategories; ++k)
    hues.at<cv::Vec3b>(0, k) = cv::Vec3b(static_cast<std::uint8_t>(k * 180 / kNumCategories), 255, 255);
  cv::cvtColor(hues, hue_bgr, cv::COLOR_HSV2BGR);
  const auto* sem = w.semantic.count(id) ? &w.semantic[id] : nullptr;
  panels.push_back(map_panel(occ, scale, [](const Eigen::Vector2d&) { return std::nullopt; },
                             [&](std::size_t i) -> std::optional<cv::Scalar> {
                               if (!sem || sem->category()[i] == 255) return std::nullopt;
                               const auto v = hue_bgr.at<cv::Vec3b>(0, std::min<int>(29, sem->category()[i]));
                               return cv::Scalar(v[0], v[1], v[2]);
                             }));
  titles.push_back("semantic map (hue: category)");
  auto px = [&](double wx, double wy) {
    return cv::Point(static_cast<int>((wx - origin.x()) / res * scale), static_cast<int>((n - (wy - origin.y()) / res) * scale));
  };
  for (std::size_t k = 0; k < panels.size(); ++k) {
    auto& img = panels[k];
    const auto& path = rec["path"];
    for (std::size_t j = 1; j < path.size(); ++j)
      cv::line(img, px(path[j - 1][0], path[j - 1][1]), px(path[j][0], path[j][1]), cv::Scalar(255, 255, 255), 2);
    cv::circle(img, px(rec["start"][0], rec["start"][1]), 6, cv::Scalar(0, 200, 0), 2);
    for (const auto& claim : rec.value("found_claims", nlohmann::json::array())) {
      // Where the agent stood when it claimed (the path holds a pose per step, maybe not the last).
      if (path.empty()) break;
      const auto at = std::min(claim["step"].get<std::size_t>() + 1, path.size() - 1);
      cv::drawMarker(img, px(path[at][0], path[at][1]), cv::Scalar(255, 0, 255), cv::MARKER_TILTED_CROSS, 14, 2);
    }
    cv::drawMarker(img, px(rec["target"]["position"][0], rec["target"]["position"][1]), cv::Scalar(0, 255, 255), cv::MARKER_STAR, 18, 2);
    cv::putText(img, titles[k], {8, 42}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
  }
  cv::Mat all;
  cv::hconcat(panels, all);
  const std::string caption = rec["scene"].get<std::string>() + ": " + rec["target"]["name"].get<std::string>() + ", " +
                              rec["outcome"]["reason"].get<std::string>() + " after " +
                              std::to_string(rec["outcome"]["actions"].get<int>()) + " actions";
  cv::putText(all, caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1);
  const std::string legend = "white: path   green circle: start   yellow star: the object   magenta x: a found claim   black: occupied   "
                             "dark: unknown";
  cv::putText(all, legend, {all.cols - 9 * static_cast<int>(legend.size()) - 10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(255, 255, 255), 1);
  std::vector<unsigned char> png;
  cv::imencode(".png", all, png);
  io::write_file_atomically(file, std::string(png.begin(), png.end()));
  return true;
}

// --jobs J: the same evaluation as J eval-nav parts side by side, merged.
int run_side_by_side(const NavArgs& a, const sim::Shard& shard) {
  const auto part_command = [&a](const sim::Shard& part, const std::string& out) {
    std::vector<std::string> argv{launch::executable_dir() + "/dafctl", "eval-nav", "--episodes", std::to_string(a.episodes), "--seed",
                                  std::to_string(a.seed), "--split", a.split, "--variants", a.variants, "--variants-file", a.variants_file,
                                  "--splits-file", a.splits_file, "--launch", a.launch, "--segmentation", a.segmentation, "--planner",
                                  a.planner, "--shard", part.str(), "--out", out, "--threads", std::to_string(stack_threads(a))};
    for (const auto& kv : a.agent_params) argv.insert(argv.end(), {"--agent-param", kv});
    return argv;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = run_eval_jobs(a.jobs, shard, a.out, part_command);
  std::fprintf(stderr, "eval-nav: %zu parts side by side in %.1f s\n", a.jobs,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  print_tables(result);
  if (!a.json.empty()) io::write_file_atomically(a.json, result.dump(2) + "\n");
  std::printf("per-episode records in %s/, the parts' logs in %s/jobs/\n", a.out.c_str(), a.out.c_str());
  return 0;
}

int run_eval_nav(const NavArgs& a) {
  // The supervisor waits for its children's signals: no thread of ours (the
  // figure watcher's DDS threads) may take them first, so block them here,
  // before any thread starts; threads inherit the mask.
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGCHLD, SIGINT, SIGTERM}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  const auto variants = comma_list(a.variants);
  const auto splits = comma_list(a.split);
  if (variants.empty() || splits.empty()) throw ConfigError("--variants and --split need at least one name");
  const auto tables = load_nav_tables(a.variants_file, a.splits_file);
  for (const auto& v : variants) tables.check_variant(v);
  for (const auto& sp : splits) (void)tables.split(sp);
  const auto shard = sim::Shard::parse(a.shard);  // before anything is written
  if (a.threads < 0 || a.threads > 64) throw ConfigError("--threads " + std::to_string(a.threads) + ": expected 1 to 64, or 0 for the default");
  if (a.jobs == 0 || a.jobs > 64) throw ConfigError("--jobs " + std::to_string(a.jobs) + ": expected 1 to 64 stacks side by side");
  if (a.jobs > 1 && !a.figures.empty()) throw ConfigError("--figures needs --jobs 1: a figure is drawn from the live topics of one stack");
  // Stacks side by side in one domain: when one ends, Fast DDS 2.9 can leave
  // a shared-memory listener of another spinning (docs/reliability.md).
  if (a.jobs > 1 && std::getenv("DAF_DOMAIN_ID"))
    throw ConfigError("--jobs " + std::to_string(a.jobs) + ": every stack needs a DDS domain of its own, and DAF_DOMAIN_ID (or --domain) "
                      "names one for all; unset it, and each part leases a free domain");
  fs::create_directories(a.out);
  if (a.jobs > 1) return run_side_by_side(a, shard);
  if (!a.figures.empty()) fs::create_directories(a.figures);
  nlohmann::json table_order = nlohmann::json::array(), variant_settings = nlohmann::json::object();
  for (const auto& v : tables.variants)
    if (std::find(variants.begin(), variants.end(), v) != variants.end()) table_order.push_back(v);
  for (const auto& sp : splits)
    for (const auto& v : variants) variant_settings[sp][v] = tables.agent_params(v, tables.split(sp));
  // What a part of a sharded run must share with the others (dafctl merge).
  const nlohmann::json settings = {{"launch", a.launch}, {"agent_params", a.agent_params}, {"variant_settings", variant_settings}};
  nlohmann::json result = {{"splits", nlohmann::json::object()}, {"episodes", a.episodes}, {"seed", a.seed},
                           {"segmentation", a.segmentation}, {"planner", a.planner}, {"variants", table_order},
                           {"settings", settings}, {"shard", shard.str()}};
  for (const auto& split : splits) {
    const auto& setup = tables.split(split);
    for (const auto& variant : variants) {
      auto spec = launch::load_launch_file(a.launch, {launch::executable_dir()});
      // Each run on a domain of its own, leased on this host, unless --domain or $DAF_DOMAIN_ID names one.
      const auto env = runtime::NodeOptions::from_environment("eval-nav");
      spec.domain_id = std::getenv("DAF_DOMAIN_ID") ? env.domain_id
                                                    : runtime::lease_free_domain(static_cast<unsigned>(getpid()) * 7919u +
                                                                                 std::hash<std::string>{}(split + variant));
      spec.topic_prefix = std::getenv("DAF_TOPIC_PREFIX") ? env.topic_prefix : "evalnav" + std::to_string(getpid()) + "/";
      dafctl::dds_flags().override_spec(spec);
      const std::string stem = a.out + "/" + split + "_" + variant;
      fs::remove(stem + ".jsonl");
      fs::remove(stem + ".claims.jsonl");
      for (auto& c : spec.components) {
        if (c.name == "sim_bridge") {
          set(c, "episodes", std::to_string(a.episodes));
          set(c, "seed", std::to_string(a.seed));
          set(c, "shard", shard.str());
          set(c, "families", setup.families);
          set(c, "split", setup.split);
          set(c, "records", stem + ".jsonl");
          // The truth goes out only for a variant that reads it (the oracles).
          const auto reads = tables.agent_params(variant, setup);
          const bool truth = std::any_of(reads.begin(), reads.end(), [](const auto& kv) {
            return (kv.first == "position_source" || kv.first == "category_source") && kv.second == "truth";
          });
          set(c, "publish_truth", truth ? "true" : "false");
          set(c, "labels", a.segmentation == "oracle" ? "true" : "false");
          // The watcher must have found the mapper's and the perception's
          // writers before episode 0: a late match gets only the latest map,
          // of a later episode (seen: no figure of episode 0).
          set(c, "start_delay", "2");
          if (const int t = stack_threads(a)) set(c, "render_threads", std::to_string(t));
        } else if (c.name == "sound_perception") {
          set(c, "model", setup.daf_model);
        } else if (c.name == "modular_predictor") {
          set(c, "model", setup.modular_model);
        } else if (c.name == "vision_mapper") {
          set(c, "segmentation", a.segmentation);
          if (const int t = stack_threads(a)) set(c, "threads", std::to_string(t));
        } else if (c.name == "agent") {
          for (const auto& [k, v] : tables.agent_params(variant, setup)) set(c, k, v);
          set(c, "planner", a.planner);
          set(c, "seed", std::to_string(a.seed));
          set(c, "claim_records", stem + ".claims.jsonl");
          for (const auto& kv : a.agent_params) {
            const auto eq = kv.find('=');
            if (eq == std::string::npos || eq == 0) throw ConfigError("--agent-param " + kv + ": expected KEY=VALUE");
            set(c, kv.substr(0, eq), kv.substr(eq + 1));
          }
        }
      }
      auto watcher = std::make_unique<Watcher>(spec.domain_id, spec.topic_prefix, !a.figures.empty());
      const int log = ::open((stem + ".log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log < 0) throw ConfigError(stem + ".log: cannot write");
      launch::SupervisorOptions opts;
      opts.output_fd = log;
      std::fprintf(stderr, "eval-nav: %s / %s: %zu episodes%s (log %s.log)\n", split.c_str(), variant.c_str(), shard.size_of(a.episodes),
                   shard.whole() ? "" : (" of shard " + shard.str() + " of " + std::to_string(a.episodes)).c_str(), stem.c_str());
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = launch::Supervisor(std::move(spec), opts).run();
      ::close(log);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      auto records = read_records(stem + ".jsonl");
      if (rc != 0 || records.size() != shard.size_of(a.episodes)) {
        const auto cause = first_error(stem + ".log");
        throw ConfigError(split + " / " + variant + ": the stack ended with code " + std::to_string(rc) + " after " +
                          std::to_string(records.size()) + " of " + std::to_string(shard.size_of(a.episodes)) + " episodes (see " + stem +
                          ".log)" + (cause.empty() ? "" : "; first error: " + cause));
      }
      join_claim_records(records, stem + ".claims.jsonl");  // the records say what each claim rested on
      {
        std::string lines;
        for (const auto& r : records) lines += r.dump() + "\n";
        io::write_file_atomically(stem + ".jsonl", lines);
      }
      FusionCount fusion;
      std::set<std::uint64_t> ids;
      for (const auto& r : records) {
        count_fusion(r, *watcher, fusion);
        ids.insert(r["episode_id"].get<std::uint64_t>());
      }
      auto figures = summarise_variant(records, fusion, secs, stem + ".jsonl");
      nlohmann::json live = {{"start_belief", start_belief_samples(records, *watcher)}};
      {
        std::lock_guard<std::mutex> lock(watcher->mutex);
        live["steps"] = watcher->step_clock.samples(ids);
      }
      io::write_file_atomically(stem + ".live.json", live.dump() + "\n");  // for dafctl merge
      add_live_figures(figures, live);
      if (figures.contains("start_belief")) {
        const auto& b = figures["start_belief"];
        std::fprintf(stderr, "eval-nav: %s / %s: the first belief's mass within 1 m of the target, median %.3f found, %.3f failed; "
                     "%zu of %zu failures under 0.05\n", split.c_str(), variant.c_str(), b["mass_within_1m_median_found"].get<double>(),
                     b["mass_within_1m_median_failed"].get<double>(), b["failed_with_under_0.05_within_1m"].get<std::size_t>(),
                     b["failed"].get<std::size_t>());
      }
      const auto& sc = figures["step_clock"];
      std::fprintf(stderr, "eval-nav: %s / %s: a step %.1f ms (median of %zu): frame to maps %.1f, maps to action %.1f, action to next frame %.1f\n",
                   split.c_str(), variant.c_str(), sc["step_ms"].get<double>(), sc["steps"].get<std::size_t>(), sc["frame_to_maps_ms"].get<double>(),
                   sc["maps_to_action_ms"].get<double>(), sc["action_to_next_frame_ms"].get<double>());
      result["splits"][split][variant] = figures;
      const auto full = figures["full_length_episodes"].get<std::size_t>();
      const auto wall_full = figures["full_length_episode_seconds_mean"].get<double>();
      const std::string full_text =
          full ? fmt::format("; {} used every action, {:.2f} s each", full, wall_full) : std::string();
      std::fprintf(stderr, "eval-nav: %s / %s: SR %.3f SPL %.3f SNA %.3f in %.1f s (%.2f s per episode%s); %zu wrong claims\n", split.c_str(),
                   variant.c_str(), figures["sr"].get<double>(), figures["spl"].get<double>(), figures["sna"].get<double>(), secs,
                   figures["episode_seconds_mean"].get<double>(), full_text.c_str(), figures["wrong_claims"].get<std::size_t>());
      std::fprintf(stderr, "eval-nav: %s / %s: %zu objects seen within 2 m, %.3f with a candidate, %.3f with one of their category\n",
                   split.c_str(), variant.c_str(), fusion.seen, figures["candidate_found_within_2m"].get<double>(),
                   figures["candidate_top1_within_2m"].get<double>());
      if (fusion.missed)
        std::fprintf(stderr, "eval-nav: %s / %s: %zu episodes left out of those counts: their last candidates did not reach eval-nav\n",
                     split.c_str(), variant.c_str(), fusion.missed);
      // The first N episodes whose maps the watcher saw; a file is named by
      // its episode's place in the run. Discovery on a loaded machine can
      // take longer than the start delay, so the first episode may be missed
      // (seen in CI) without the figures being lost.
      if (!a.figures.empty())
        for (std::size_t k = 0, drawn = 0; k < records.size() && drawn < a.figure_episodes; ++k)
          drawn += draw_figure(records[k], *watcher, a.figures + "/" + split + "_" + variant + "_" + std::to_string(k) + ".png");
    }
  }
  // The paper's table IV layout, then the toolkit's variant.
  print_tables(result);
  io::write_file_atomically(a.out + "/evaluation.json", result.dump(2) + "\n");  // for dafctl merge
  if (!a.json.empty()) io::write_file_atomically(a.json, result.dump(2) + "\n");
  if (!a.figures.empty()) std::printf("\nfigures in %s/\n", a.figures.c_str());
  std::printf("per-episode records and logs in %s/\n", a.out.c_str());
  return 0;
}

struct NavCommands final : CommandFamily {
  NavArgs a;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* ev = app.add_subcommand("eval-nav", "Navigation evaluation: SR, SPL, SNA per agent variant, with the real processes over DDS");
    ev->add_option("--episodes", a.episodes, "episodes per variant")->capture_default_str();
    ev->add_option("--seed", a.seed, "seed of the episodes")->capture_default_str();
    ev->add_option("--split", a.split, "test | val | kitchen-to-study | study-to-kitchen (comma-separated for several; --splits-file)")
        ->capture_default_str();
    ev->add_option("--variants", a.variants,
                   "comma-separated: modular_baseline, loss_map, daf_position, daf_category, full_paper, modular_belief, full, oracle, oracle_paper, random "
                   "(--variants-file)")
        ->capture_default_str();
    ev->add_option("--variants-file", a.variants_file, "the variants: the agent's settings of each")->capture_default_str();
    ev->add_option("--splits-file", a.splits_file, "the splits: room families, rooms and the two sound models of each")->capture_default_str();
    ev->add_option("--json", a.json, "write {\"splits\": {SPLIT: {VARIANT: {sr, spl, sna, episodes}}}}");
    ev->add_option("--figures", a.figures, "directory for figure-5 pictures (loss map, semantic map, path, the object)");
    ev->add_option("--figure-episodes", a.figure_episodes, "pictures of the first N episodes of each variant whose maps were seen")->capture_default_str();
    ev->add_option("--out", a.out, "per-episode records (JSON lines), evaluation.json and the stack's logs")->capture_default_str();
    ev->add_option("--shard", a.shard, "play only part K of N (K in 0..N-1): the episodes k with k mod N == K; dafctl merge joins the parts")
        ->capture_default_str();
    ev->add_option("--jobs", a.jobs,
                   "stacks side by side on this machine, each playing a part of the episodes, merged as dafctl merge does (same "
                   "records and metrics; a lockstep stack leaves cores idle)")
        ->capture_default_str();
    ev->add_option("--threads", a.threads,
                   "threads of each stack's segmentation and render (the results do not depend on it); 0: the launch file's for "
                   "one stack, the cores shared out for --jobs")
        ->capture_default_str();
    ev->add_option("--launch", a.launch, "the stack's launch file")->capture_default_str();
    ev->add_option("--segmentation", a.segmentation, "model | oracle")->capture_default_str();
    ev->add_option("--planner", a.planner, "astar | ompl_prmstar | ompl_rrtstar")->capture_default_str();
    ev->add_option("--agent-param", a.agent_params, "KEY=VALUE for every variant's agent, over the variant's own (for tuning on --split val)");
    ev->callback([this, &action] { action = [this] { return run_eval_nav(a); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(NavCommands, 90)

}  // namespace daf::dafctl
