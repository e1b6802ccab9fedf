// daf.model: a trained model directory (models/daf, models/modular_predictor)
// from Python: what it infers from a clip, its loss map and its belief, as
// `dafctl lossmap` and the sound-perception process compute them.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <thread>

#include "arrays.hpp"
#include "daf/config/config_error.hpp"
#include "daf/frames.hpp"
#include "daf/io/io_error.hpp"
#include "daf/model/belief_renderer.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/loss_map.hpp"
#include "daf/model/model_file.hpp"
#include "daf/model/sound_metrics.hpp"
#include "daf/model/torch_threads.hpp"
#include "daf/taxonomy.hpp"

namespace daf::python {
namespace {

using model::AgentPose;

AgentPose pose_from(const std::vector<double>& p) {
  if (p.size() != 3) throw py::value_error("pose must be 3 numbers (x, y, yaw in radians), got " + std::to_string(p.size()));
  return {p[0], p[1], p[2]};
}

py::tuple world_of(const std::array<double, 2>& ego, const AgentPose& a) {
  const auto w = daf::ego_to_world(Eigen::Vector2d(ego[0], ego[1]), Eigen::Vector2d(a.x, a.y), a.yaw);
  return py::make_tuple(w.x(), w.y());
}

py::dict loss_map_dict(model::LossMap&& map) {
  const py::ssize_t n = map.grid.cells;
  py::dict d;
  d["values"] = owning_array(std::move(map.values), {n, n});
  py::list minima;
  for (const auto& m : map.minima) {
    py::dict e;
    e["ego"] = py::make_tuple(m.ego[0], m.ego[1]);
    e["world"] = py::make_tuple(m.world[0], m.world[1]);
    e["cell"] = py::make_tuple(m.col, m.row);
    e["value"] = m.value;
    minima.append(e);
  }
  d["minima"] = minima;
  d["resolution"] = map.grid.resolution;
  const auto o = map.origin_world();
  d["origin_world"] = py::make_tuple(o[0], o[1]);
  d["origin_yaw"] = map.agent.yaw;
  return d;
}

py::dict belief_dict(model::Belief&& b) {
  const py::ssize_t n = b.grid.cells;
  py::dict d;
  const auto point = b.point;
  const auto agent = b.agent;
  d["probability"] = owning_array(std::move(b.probability), {n, n});
  d["point_ego"] = py::make_tuple(point[0], point[1]);
  d["point_world"] = world_of(point, agent);
  d["resolution"] = b.grid.resolution;
  return d;
}

// A model directory, loaded once; every call infers from one clip.
class Model {
 public:
  Model(const std::string& dir, int threads) : dir_(dir) {
    if (threads < 0) throw py::value_error("threads must be >= 0 (0: every core), got " + std::to_string(threads));
    model::configure_torch(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    py::gil_scoped_release unlocked;
    model_ = std::make_unique<model::DafModel>(model::DafModel::load(dir));
    renderer_ = std::make_unique<model::BeliefRenderer>(*model_);
    if (renderer_->has_loss_map()) loss_maps_ = std::make_unique<model::LossMapRenderer>(*model_);
  }

  bool has_loss_map() const { return renderer_->has_loss_map(); }
  bool has_belief() const { return model_->belief.has_value(); }
  const std::string& dir() const { return dir_; }

  py::dict infer(const py::array& clip, int sample_rate) {
    const auto [input, inf] = run(clip, sample_rate);
    return inference_dict(inf);
  }

  py::dict loss_map(const py::array& clip, int sample_rate, const std::vector<double>& pose) {
    require_loss_map();
    const auto agent = pose_from(pose);
    const auto [input, inf] = run(clip, sample_rate);
    model::LossMap map;
    {
      py::gil_scoped_release unlocked;
      map = loss_maps_->render(inf, input.psd, agent);
    }
    return loss_map_dict(std::move(map));
  }

  // The inference, the belief of the model's published recipe and, with a
  // generator, the loss map it stands on: what sound perception publishes.
  py::dict analyse(const py::array& clip, int sample_rate, const std::vector<double>& pose) {
    if (!has_belief()) throw py::value_error(dir_ + ": no belief calibration in the manifest (dafctl calibrate adds one)");
    const auto agent = pose_from(pose);
    const auto [input, inf] = run(clip, sample_rate);
    model::LossMap map;
    std::optional<model::Belief> belief;
    {
      py::gil_scoped_release unlocked;
      belief = renderer_->render(inf, input.psd, agent, model::published_recipe(*model_), has_loss_map() ? &map : nullptr);
    }
    auto inference = inference_dict(inf);
    inference["world"] = world_of({inf.estimate.ego[0], inf.estimate.ego[1]}, agent);
    py::dict d;
    d["inference"] = inference;
    d["belief"] = belief_dict(std::move(*belief));
    d["loss_map"] = has_loss_map() ? py::object(loss_map_dict(std::move(map))) : py::none();
    return d;
  }

 private:
  std::pair<model::SoundInput, model::Inference> run(const py::array& clip, int sample_rate) {
    const auto audio = clip_from_array(clip, sample_rate);
    py::gil_scoped_release unlocked;
    model::check_clip(audio);
    auto input = model::make_sound_input(audio, model_->config.input);
    auto inf = model::infer(*model_, input);
    return {std::move(input), std::move(inf)};
  }

  void require_loss_map() const {
    if (!has_loss_map()) throw py::value_error(dir_ + ": a loss map needs a DAF (a generator with a PSD target)");
  }

  static py::dict inference_dict(const model::Inference& inf) {
    const auto pc = model::softmax(inf.estimate.category.data(), kNumCategories);
    const auto pm = model::softmax(inf.estimate.material.data(), kNumMaterials);
    const int c = model::top_k(pc.data(), kNumCategories, 1)[0], mat = model::top_k(pm.data(), kNumMaterials, 1)[0];
    std::vector<float> stdev;
    for (float lv : inf.logvar) stdev.push_back(std::exp(0.5f * lv));
    py::dict d;
    d["ego"] = py::make_tuple(inf.estimate.ego[0], inf.estimate.ego[1]);
    d["category"] = std::string(kCategoryNames[static_cast<std::size_t>(c)]);
    d["material"] = std::string(kMaterialNames[static_cast<std::size_t>(mat)]);
    const auto nc = static_cast<py::ssize_t>(pc.size()), nm = static_cast<py::ssize_t>(pm.size());
    d["category_prob"] = owning_array(std::vector<float>(pc), {nc});
    d["material_prob"] = owning_array(std::vector<float>(pm), {nm});
    const auto nz = static_cast<py::ssize_t>(inf.mu.size());
    d["latent_mean"] = owning_array(std::vector<float>(inf.mu), {nz});
    d["latent_std"] = owning_array(std::move(stdev), {nz});
    return d;
  }

  std::string dir_;
  std::unique_ptr<model::DafModel> model_;
  std::unique_ptr<model::BeliefRenderer> renderer_;
  std::unique_ptr<model::LossMapRenderer> loss_maps_;  // the grid's features computed once
};

}  // namespace
}  // namespace daf::python

PYBIND11_MODULE(_model, m) {
  using namespace daf::python;
  m.doc() = "A trained DAF or modular predictor: inference, loss map and belief (docs/python.md).";
  errors_as_value_error<daf::config::ConfigError, daf::model::ModelError, daf::model::ClipError, daf::io::IoError>();
  m.attr("CATEGORY_NAMES") = std::vector<std::string>(daf::kCategoryNames.begin(), daf::kCategoryNames.end());
  m.attr("MATERIAL_NAMES") = std::vector<std::string>(daf::kMaterialNames.begin(), daf::kMaterialNames.end());
  py::class_<Model>(m, "Model", "A model directory (models/daf: the DAF; models/modular_predictor).")
      .def(py::init<const std::string&, int>(), py::arg("dir") = std::string(DAF_SOURCE_DIR "/models/daf"),
           py::arg("threads") = 0, "Loads DIR; THREADS LibTorch threads (0: every core).")
      .def_property_readonly("dir", &Model::dir)
      .def_property_readonly("has_loss_map", &Model::has_loss_map)
      .def_property_readonly("has_belief", &Model::has_belief)
      .def("infer", &Model::infer, py::arg("clip"), py::arg("sample_rate") = 44100,
           "clip: frames x 2 float32 -> {'ego', 'category', 'material', 'category_prob', 'material_prob', "
           "'latent_mean', 'latent_std'}.")
      .def("loss_map", &Model::loss_map, py::arg("clip"), py::arg("sample_rate") = 44100,
           py::arg("pose") = std::vector<double>{0, 0, 0},
           "The loss map (paper Algorithm 1) for a listener at POSE (x, y, yaw in radians): "
           "{'values': cells x cells float32 [row, col], 'minima', 'resolution', 'origin_world', 'origin_yaw'}.")
      .def("analyse", &Model::analyse, py::arg("clip"), py::arg("sample_rate") = 44100,
           py::arg("pose") = std::vector<double>{0, 0, 0},
           "{'inference', 'belief': {'probability': cells x cells, 'point_ego', 'point_world'}, 'loss_map'}: "
           "what sound perception publishes.");
}
