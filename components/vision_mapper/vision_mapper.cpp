#include "vision_mapper.hpp"

#include <chrono>

#include "daf/model/torch_threads.hpp"

namespace daf::vision_mapper {

VisionMapper::VisionMapper(int argc, char** argv) : Component("vision_mapper", argc, argv) {}

void VisionMapper::on_start() {
  allow_config_keys({"segmentation", "model", "threads", "segmentation_scale", "resolution", "cells", "stride", "obstacle_min_height",
                     "obstacle_max_height", "max_depth", "min_obstacle_hits", "min_object_evidence", "min_object_share",
                     "min_object_probability"});
  const auto& c = config();
  const auto mode = c.get_or<std::string>("segmentation", "model");
  if (mode != "model" && mode != "oracle") throw config::ConfigError(c.where("segmentation") + ": expected model or oracle, got '" + mode + "'");
  oracle_ = mode == "oracle";
  if (!oracle_) {
    model::configure_torch(c.get_or<int>("threads", 1));
    seg_scale_ = c.get_or<int>("segmentation_scale", seg_scale_);
    if (seg_scale_ != 1 && seg_scale_ != 2) throw config::ConfigError(c.where("segmentation_scale") + ": expected 1 or 2");
    const auto dir = c.get_or<std::string>("model", std::string(DAF_MODELS_DIR) + "/seg");
    try {
      segmenter_ = std::make_unique<vision::Segmenter>(vision::Segmenter::load(dir));
    } catch (const model::ModelError& e) {
      throw config::ConfigError(e.what());
    }
  }
  map_config_.resolution = c.get_or<double>("resolution", map_config_.resolution);
  map_config_.cells = c.get_or<int>("cells", map_config_.cells);
  map_config_.stride = c.get_or<int>("stride", map_config_.stride);
  map_config_.obstacle_min_height = c.get_or<double>("obstacle_min_height", map_config_.obstacle_min_height);
  map_config_.obstacle_max_height = c.get_or<double>("obstacle_max_height", map_config_.obstacle_max_height);
  map_config_.max_depth = static_cast<float>(c.get_or<double>("max_depth", map_config_.max_depth));
  map_config_.min_obstacle_hits = c.get_or<int>("min_obstacle_hits", map_config_.min_obstacle_hits);
  map_config_.min_object_evidence = static_cast<float>(c.get_or<double>("min_object_evidence", map_config_.min_object_evidence));
  map_config_.min_object_share = static_cast<float>(c.get_or<double>("min_object_share", map_config_.min_object_share));
  map_config_.min_object_probability =
      static_cast<float>(c.get_or<double>("min_object_probability", map_config_.min_object_probability));
  if (!(map_config_.resolution > 0) || map_config_.cells < 1 || map_config_.cells > 4096 || map_config_.stride < 1)
    throw config::ConfigError(c.where() + ": resolution > 0, cells 1..4096 and stride >= 1 are needed");
  map_ = std::make_unique<vision::TopDownMap>(map_config_);
  occupancy_out_ = output<daf_msgs::OccupancyGrid>("occupancy", "latched");
  semantic_out_ = output<daf_msgs::SemanticGrid>("semantic", "latched");
  candidates_out_ = output<daf_msgs::ObjectCandidates>("candidates", "latched");
  rgbd_in_ = input<daf_msgs::RgbdFrame>("rgbd", "frames");
  rgbd_in_->on_message(join_.feeder(frames_));
  start_in_ = input<daf_msgs::EpisodeStart>("episode_start", "latched");
  start_in_->on_message([this](const daf_msgs::EpisodeStart& s) { join_.start(s); });
  join_.run<daf_msgs::RgbdFrame>(frames_, [this](runtime::StepJoin::Step& s, const daf_msgs::RgbdFrame& f) { on_frame(s, f); });
  spdlog::info("{}: {} segmentation, {} x {} cells of {} m", name(), mode, map_config_.cells, map_config_.cells,
               map_config_.resolution);
}

void VisionMapper::on_stop() {
  rgbd_in_.reset();
  start_in_.reset();
  join_.stop();
}

void VisionMapper::on_frame(runtime::StepJoin::Step&, const daf_msgs::RgbdFrame& f) {
  // The simulator sends a step again while nobody answers it (its
  // repeat_period): the view is in the maps already, so the maps go out
  // again for a late joiner, and the evidence is not counted twice.
  const std::pair<std::uint64_t, std::uint32_t> step{f.header().episode_id(), f.header().seq()};
  if (mapped_step_ == step) return publish(f.header());
  const bool first = !mapped_step_.has_value();
  mapped_step_ = step;
  handle(f);
  // After a (re)start, the first view mapped says the frames reach this process.
  if (first) spdlog::info("{}: first view mapped: episode {} step {}", name(), step.first, step.second);
}

void VisionMapper::handle(const daf_msgs::RgbdFrame& f) {
  const auto t0 = std::chrono::steady_clock::now();
  const int w = static_cast<int>(f.width()), h = static_cast<int>(f.height());
  if (oracle_ && f.category().empty()) {
    report_error("dropped frame seq " + std::to_string(f.header().seq()) + ": oracle segmentation needs the category labels");
    return;
  }
  const auto& p = f.camera_pose();
  vision::CameraPose pose{{p.x(), p.y(), p.z()}, Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz())};
  if (!episode_ || *episode_ != f.header().episode_id()) {
    episode_ = f.header().episode_id();
    map_->reset({p.x(), p.y()});
  }
  const vision::Intrinsics k{f.intrinsics().fx(), f.intrinsics().fy(), f.intrinsics().cx(), f.intrinsics().cy()};
  const vision::DepthView view{w, h, f.depth().data()};
  if (oracle_) {
    map_->integrate(view, k, pose, f.category().data());
  } else {
    const auto seg = segmenter_->segment(f.rgb().data(), f.depth().data(), w, h, seg_scale_, static_cast<float>(k.fx));
    const vision::PixelProbabilities probs{seg.object_prob.data(), seg.category_prob.data(), seg.scale};
    map_->integrate(view, k, pose, nullptr, &probs);
  }
  publish(f.header());
  spdlog::debug("{}: frame {} mapped in {:.1f} ms", name(), f.header().seq(),
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

void VisionMapper::publish(const daf_msgs::MessageHeader& in) {
  daf_msgs::MessageHeader header = in;
  header.stamp_ns(runtime::monotonic_ns());
  header.frame_id("world");
  daf_msgs::GridInfo info;
  info.resolution(map_config_.resolution);
  info.origin_x(map_->origin().x());
  info.origin_y(map_->origin().y());
  info.origin_yaw(0);
  info.width(static_cast<std::uint32_t>(map_config_.cells));
  info.height(static_cast<std::uint32_t>(map_config_.cells));
  daf_msgs::OccupancyGrid occ;
  occ.header(header);
  occ.info(info);
  occ.cells(map_->occupancy_cells());
  occ.confidence(map_->occupancy_confidence());
  daf_msgs::SemanticGrid sem;
  sem.header(header);
  sem.info(info);
  sem.num_categories(daf::kNumCategories);
  const auto objects = map_->object_cells();
  sem.category(objects.category);
  sem.confidence(objects.share);
  daf_msgs::ObjectCandidates cand;
  cand.header(header);
  for (const auto& c : map_->candidates(objects)) {
    daf_msgs::ObjectCandidate o;
    o.x(c.position.x());
    o.y(c.position.y());
    o.category(static_cast<std::uint16_t>(c.category));
    std::copy(c.category_prob.begin(), c.category_prob.end(), o.category_prob().begin());
    o.score(c.score);
    o.cells(static_cast<std::uint32_t>(c.cells));
    cand.candidates().push_back(o);
  }
  // What the agent waits for first; the semantic map is for watchers.
  if (!occupancy_out_->publish(occ) || !candidates_out_->publish(cand) || !semantic_out_->publish(sem))
    report_error("could not publish the maps of frame " + std::to_string(in.seq()));
}

}  // namespace daf::vision_mapper
