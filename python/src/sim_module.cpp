// daf.sim: the embedded simulator's library (sim_bridge/include/daf/sim)
// from Python: room families and scenes, trials and their sound at the
// ears, room impulse responses, episodes with their RGB-D views.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

#include "arrays.hpp"
#include "fftw_safety.hpp"
#include "json_objects.hpp"
#include "daf/config/config.hpp"
#include "daf/io/io_error.hpp"
#include "daf/sim/binaural_rir.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/episode_config.hpp"
#include "daf/sim/materials.hpp"
#include "daf/sim/rt60.hpp"
#include "daf/sim/scene.hpp"
#include "daf/sim/success_rule.hpp"
#include "daf/sim/trial.hpp"
#include "daf/sim/vector_env.hpp"

namespace daf::python {
namespace {

using namespace daf::sim;

py::tuple tuple2(const Eigen::Vector2d& v) { return py::make_tuple(v.x(), v.y()); }
py::tuple tuple3(const Eigen::Vector3d& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

Eigen::Vector3d vector3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw py::value_error(std::string(what) + " must be 3 numbers (x, y, z), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

std::string default_dir() { return DAF_SIM_CONFIG_DIR; }

RoomFamily load_family(const std::string& name, const std::string& config_dir) {
  return RoomFamily::load(config_dir + "/" + name + ".yaml");
}

ShoeboxRoom make_room(const std::vector<double>& size, py::object absorption, py::object materials) {
  const auto dims = vector3(size, "size");
  if (absorption.is_none() == materials.is_none())
    throw py::value_error("give exactly one of absorption=A and materials=(floor, walls, ceiling)");
  ShoeboxRoom room;
  if (!absorption.is_none()) {
    const double alpha = absorption.cast<double>();
    if (!(alpha >= 0 && alpha <= 1)) throw py::value_error("absorption " + std::to_string(alpha) + ": must be in [0, 1]");
    room = ShoeboxRoom::uniform_absorption(dims, alpha);
  } else {
    const auto m = materials.cast<std::vector<std::string>>();
    if (m.size() != 3) throw py::value_error("materials must be 3 names: floor, walls, ceiling");
    room = ShoeboxRoom::from_materials(dims, m[0], m[1], m[2]);
  }
  room.validate();
  return room;
}

RirOptions rir_options(int order, bool late_tail, std::uint64_t seed, double duration_s) {
  if (order < 0 || order > 150) throw py::value_error("order " + std::to_string(order) + ": must be in 0..150");
  if (!(duration_s >= 0)) throw py::value_error("duration_s must be >= 0 (0: 1.2 x the longest T60)");
  RirOptions o;
  o.order = order;
  o.late_tail = late_tail;
  o.seed = seed;
  o.duration_s = duration_s;
  return o;
}

// Samples (frames x 2, float32) of a trial's sound, without a copy.
py::array sound_samples(TrialSound&& s) {
  const auto frames = static_cast<py::ssize_t>(s.interleaved.size() / 2);
  return owning_array(std::move(s.interleaved), {frames, 2});
}

// A view as four arrays (copies: the episode reuses its buffers every step).
py::dict view_arrays(const RgbdImage& v) {
  const py::ssize_t h = v.height, w = v.width;
  py::dict d;
  d["rgb"] = py::array_t<std::uint8_t>({h, w, py::ssize_t{3}}, v.rgb.data());
  d["depth"] = py::array_t<float>({h, w}, v.depth.data());
  d["category"] = py::array_t<std::uint8_t>({h, w}, v.category.data());
  d["instance"] = py::array_t<std::uint16_t>({h, w}, v.instance.data());
  return d;
}

py::dict pose_dict(const AgentPose& p) {
  py::dict d;
  d["x"] = p.x;
  d["y"] = p.y;
  d["yaw"] = p.yaw;
  return d;
}

py::dict result_dict(const EpisodeResult& r) {
  py::dict d;
  d["done"] = r.done;
  d["success"] = r.success;
  d["reason"] = r.reason;
  d["spl"] = r.score.spl;
  d["sna"] = r.score.sna;
  d["spl_toolkit"] = r.score.spl_toolkit;
  d["sna_toolkit"] = r.score.sna_toolkit;
  d["path_length"] = r.path_length;
  d["shortest_path"] = r.shortest_path;
  d["final_distance"] = r.final_distance;
  d["actions"] = r.actions;
  d["min_actions"] = r.min_actions;
  d["collisions"] = r.collisions;
  d["height_adjustments"] = r.height_adjustments;
  d["torso_limits"] = r.torso_limits;
  d["found_claims"] = r.found_claims;
  return d;
}

Action action_from(const py::object& a) {
  if (py::isinstance<Action>(a)) return a.cast<Action>();
  if (py::isinstance<py::str>(a)) {
    const auto s = a.cast<std::string>();
    if (const auto k = action_named(s)) return *k;
    throw py::value_error("unknown action '" + s + "': expected move_forward, turn_left, turn_right, found, torso_up or torso_down");
  }
  if (py::isinstance<py::int_>(a)) {
    const long k = a.cast<long>();
    if (k < 0 || k >= kNumActions)
      throw py::value_error("unknown action " + std::to_string(k) + ": expected 0..5 (move_forward, turn_left, turn_right, found, torso_up, torso_down)");
    return static_cast<Action>(k);
  }
  throw py::type_error("an action is a daf.sim.Action, its name or its number 0..5, got " +
                       py::str(py::type::of(a)).cast<std::string>());
}

void bind_scenes(py::module_& m) {
  py::class_<RoomFamily>(m, "RoomFamily", "Rooms of a family, as config/sim/<family>.yaml describes them.")
      .def_static("load", &RoomFamily::load, py::arg("yaml_file"))
      .def_readonly("name", &RoomFamily::name)
      .def_readonly("instances", &RoomFamily::instances)
      .def_readonly("splits", &RoomFamily::splits)
      .def_readonly("source", &RoomFamily::source)
      .def("split_instances", &RoomFamily::split_instances, py::arg("split"));
  m.def("family", &load_family, py::arg("name"), py::arg("config_dir") = default_dir(),
        "The room family NAME (kitchen, study) from CONFIG_DIR/NAME.yaml.");

  py::class_<Furniture>(m, "Furniture")
      .def_readonly("type", &Furniture::type)
      .def_property_readonly("min", [](const Furniture& f) { return tuple2(f.min); })
      .def_property_readonly("max", [](const Furniture& f) { return tuple2(f.max); })
      .def_readonly("height", &Furniture::height);
  py::class_<Scene>(m, "Scene", "One room: a shoebox with its materials and furniture.")
      .def_readonly("id", &Scene::id)
      .def_readonly("family", &Scene::family)
      .def_readonly("index", &Scene::index)
      .def_property_readonly("size", [](const Scene& s) { return tuple3(s.room.size); })
      .def_readonly("floor_material", &Scene::floor_material)
      .def_readonly("wall_material", &Scene::wall_material)
      .def_readonly("ceiling_material", &Scene::ceiling_material)
      .def_readonly("furniture", &Scene::furniture)
      .def("is_free", [](const Scene& s, double x, double y, double clearance) { return s.is_free({x, y}, clearance); },
           py::arg("x"), py::arg("y"), py::arg("clearance") = 0.0)
      .def("rt60", [](const Scene& s) { const auto t = eyring_rt60(s.room); return std::vector<double>(t.begin(), t.end()); },
           "Eyring T60 per octave band (125 Hz .. 4 kHz), s.");
  m.def("make_scene",
        [](const RoomFamily& f, int index) {
          if (index < 0 || index >= f.instances)
            throw py::value_error("room " + std::to_string(index) + ": the " + f.name + " family has rooms 0.." +
                                  std::to_string(f.instances - 1));
          return make_scene(f, index);
        },
        py::arg("family"), py::arg("index"), "Room INDEX of a family: depends on (family, index) alone.");

  py::class_<Category>(m, "Category")
      .def_readonly("name", &Category::name)
      .def_readonly("form", &Category::form)
      .def_readonly("materials", &Category::materials);
  py::class_<ObjectCatalog>(m, "ObjectCatalog", "The objects' categories and materials (config/sim/objects.yaml).")
      .def_static("load", &ObjectCatalog::load, py::arg("yaml_file"))
      .def_readonly("categories", &ObjectCatalog::categories)
      .def_property_readonly("category_names", [](const ObjectCatalog& c) {
        std::vector<std::string> n;
        for (const auto& k : c.categories) n.push_back(k.name);
        return n;
      });
  m.def("catalog", [](const std::string& dir) { return ObjectCatalog::load(dir + "/objects.yaml"); },
        py::arg("config_dir") = default_dir());
  py::class_<Hrtf>(m, "Hrtf", "A head-related transfer function from a SOFA file (libmysofa).")
      .def(py::init<const std::string&, double>(), py::arg("sofa_file") = std::string(kDefaultSofaFile),
           py::arg("sample_rate") = 44100.0);
}

void bind_trials(py::module_& m) {
  py::class_<ObjectInstance>(m, "ObjectInstance")
      .def_readonly("category", &ObjectInstance::category)
      .def_readonly("material", &ObjectInstance::material)
      .def_readonly("size", &ObjectInstance::size)
      .def_readonly("mass", &ObjectInstance::mass)
      .def_property_readonly("extent", [](const ObjectInstance& o) { return tuple3(o.extent); });
  py::class_<Trial>(m, "Trial", "One Find-Fallen trial: the target, its fall, the distractors and the agent's start.")
      .def_readonly("seed", &Trial::seed)
      .def_readonly("target", &Trial::target)
      .def_property_readonly("agent", [](const Trial& t) { return pose_dict(t.agent); })
      .def_property_readonly("drop", [](const Trial& t) { return tuple2(t.drop); })
      .def_readonly("drop_height", &Trial::drop_height)
      .def_property_readonly("rest", [](const Trial& t) { return tuple2(t.rest()); })
      .def_property_readonly("egocentric", [](const Trial& t) { return tuple2(t.egocentric()); })
      .def_property_readonly("impacts", [](const Trial& t) { return t.fall.impacts.size(); })
      .def_property_readonly("distractors", [](const Trial& t) {
        py::list l;
        for (const auto& d : t.distractors) l.append(py::make_tuple(d.object, tuple2(d.position)));
        return l;
      });
  m.def("sample_trial",
        [](const Scene& s, const ObjectCatalog& c, std::uint64_t seed) {
          py::gil_scoped_release unlocked;
          return sample_trial(s, c, seed);
        },
        py::arg("scene"), py::arg("catalog"), py::arg("seed"));
  m.def("trial_sound",
        [](const Trial& t, const Scene& s, const ObjectCatalog& c, const Hrtf& h) {
          TrialSound sound;
          {
            py::gil_scoped_release unlocked;
            sound = render_trial_sound(t, s, c, h);
          }
          const int rate = sound.sample_rate;
          auto times = sound.impact_times_s;
          return py::make_tuple(sound_samples(std::move(sound)), rate, times);
        },
        py::arg("trial"), py::arg("scene"), py::arg("catalog"), py::arg("hrtf"),
        "The fall's sound at the agent's ears: (samples frames x 2 float32, sample_rate, impact times in s).");
  m.def("impact",
        [](const std::string& family, std::uint64_t seed, int room, const std::string& config_dir, const std::string& sofa) {
          const auto fam = load_family(family, config_dir);
          const auto catalog = ObjectCatalog::load(config_dir + "/objects.yaml");
          const int index = room >= 0 ? room : static_cast<int>(seed % static_cast<std::uint64_t>(fam.instances));
          if (index >= fam.instances)
            throw py::value_error("room " + std::to_string(room) + ": the " + family + " family has rooms 0.." + std::to_string(fam.instances - 1));
          nlohmann::json meta;
          TrialSound sound;
          {
            py::gil_scoped_release unlocked;
            const auto scene = make_scene(fam, index);
            const auto trial = sample_trial(scene, catalog, seed);
            const Hrtf hrtf(sofa);
            sound = render_trial_sound(trial, scene, catalog, hrtf);
            meta = trial_metadata(trial, scene, catalog, sound);
          }
          return py::make_tuple(sound_samples(std::move(sound)), to_python(meta));
        },
        py::arg("family"), py::arg("seed"), py::arg("room") = -1, py::arg("config_dir") = default_dir(),
        py::arg("sofa_file") = std::string(kDefaultSofaFile),
        "What `dafctl sim impact` writes: (samples frames x 2 float32 at 44.1 kHz, metadata dict). "
        "The room is seed mod the family's rooms unless given.");
}

void bind_rirs(py::module_& m) {
  m.def("room_impulse_response",
        [](const std::vector<double>& size, const std::vector<double>& source, const std::vector<double>& listener,
           py::object absorption, py::object materials, int order, bool late_tail, std::uint64_t seed, double duration_s) {
          const auto room = make_room(size, absorption, materials);
          const auto o = rir_options(order, late_tail, seed, duration_s);
          std::vector<double> h;
          {
            py::gil_scoped_release unlocked;
            h = sim::room_impulse_response(room, vector3(source, "source"), vector3(listener, "listener"), o);
          }
          const auto n = static_cast<py::ssize_t>(h.size());
          return owning_array(std::move(h), {n});
        },
        py::arg("size"), py::arg("source"), py::arg("listener"), py::arg("absorption") = py::none(),
        py::arg("materials") = py::none(), py::arg("order") = 3, py::arg("late_tail") = true, py::arg("seed") = 1,
        py::arg("duration_s") = 0.0,
        "Mono RIR of a shoebox (float64 at 44.1 kHz), as `dafctl sim rir` writes it.");
  m.def("binaural_room_impulse_response",
        [](const std::vector<double>& size, const std::vector<double>& source, const std::vector<double>& listener,
           double yaw_deg, const Hrtf& hrtf, py::object absorption, py::object materials, int order, bool late_tail,
           std::uint64_t seed, double duration_s) {
          const auto room = make_room(size, absorption, materials);
          const auto o = rir_options(order, late_tail, seed, duration_s);
          BinauralRir h;
          {
            py::gil_scoped_release unlocked;
            h = sim::binaural_room_impulse_response(room, vector3(source, "source"), vector3(listener, "listener"),
                                                    yaw_deg * M_PI / 180, hrtf, o);
          }
          std::vector<double> both(2 * h.left.size());
          for (std::size_t i = 0; i < h.left.size(); ++i) both[2 * i] = h.left[i], both[2 * i + 1] = h.right[i];
          const auto n = static_cast<py::ssize_t>(h.left.size());
          return owning_array(std::move(both), {n, 2});
        },
        py::arg("size"), py::arg("source"), py::arg("listener"), py::arg("yaw_deg"), py::arg("hrtf"),
        py::arg("absorption") = py::none(), py::arg("materials") = py::none(), py::arg("order") = 3,
        py::arg("late_tail") = true, py::arg("seed") = 1, py::arg("duration_s") = 0.0,
        "Binaural RIR (frames x 2 float64, left then right) for a listener looking YAW_DEG from +x.");
}

void bind_episodes(py::module_& m) {
  py::enum_<Action>(m, "Action")
      .value("MOVE_FORWARD", Action::MoveForward)
      .value("TURN_LEFT", Action::TurnLeft)
      .value("TURN_RIGHT", Action::TurnRight)
      .value("FOUND", Action::Found)
      .value("TORSO_UP", Action::TorsoUp)
      .value("TORSO_DOWN", Action::TorsoDown);
  m.def("action", &action_from, py::arg("action"), "An Action from itself, its name (move_forward, ...) or number 0..3.");

  py::class_<RewardConfig>(m, "RewardConfig", "Find Fallen's reward terms (sim_bridge/include/daf/sim/find_fallen_reward.hpp).")
      .def(py::init<>())
      .def_readwrite("step_cost", &RewardConfig::step_cost)
      .def_readwrite("success", &RewardConfig::success)
      .def_readwrite("approach", &RewardConfig::approach)
      .def_readwrite("min_move", &RewardConfig::min_move)
      .def("validate", &RewardConfig::validate);

  py::class_<EpisodeConfig>(m, "EpisodeConfig", "Episode settings (config/sim/serve.yaml documents every key).")
      .def_static("load",
                  [](const std::string& yaml) { return episode_config_from(config::Config::load_file(yaml)); },
                  py::arg("yaml_file"))
      .def_readwrite("families", &EpisodeConfig::families)
      .def_readwrite("split", &EpisodeConfig::split)
      .def_readwrite("max_steps", &EpisodeConfig::max_steps)
      .def_readwrite("max_found_claims", &EpisodeConfig::max_found_claims)
      .def_readwrite("render_threads", &EpisodeConfig::render_threads)
      .def_readwrite("reward", &EpisodeConfig::reward)
      .def("set_resolution", [](EpisodeConfig& c, int side) { c.camera.width = c.camera.height = side; }, py::arg("side"),
           "A square camera of SIDE pixels (the field of view unchanged).")
      .def("set_shading",
           [](EpisodeConfig& c, const std::string& shading) {
             if (shading != "textured" && shading != "flat")
               throw py::value_error("shading must be 'textured' or 'flat', got '" + shading + "'");
             c.camera.textured = shading == "textured";
           },
           py::arg("shading"), "textured (the benchmark's look) or flat (base colours: cheaper, for training).")
      .def_property_readonly("camera", [](const EpisodeConfig& c) {
        py::dict d;
        d["width"] = c.camera.width;
        d["height"] = c.camera.height;
        d["fov_deg"] = c.camera.horizontal_fov * 180 / M_PI;
        d["mount_height"] = c.camera.mount_height;
        d["tilt_deg"] = c.camera.tilt * 180 / M_PI;
        d["shading"] = c.camera.textured ? "textured" : "flat";
        d["torso"] = py::dict(py::arg("min_height") = c.body.torso.min_height, py::arg("max_height") = c.body.torso.max_height,
                              py::arg("up") = c.body.torso.up, py::arg("down") = c.body.torso.down);
        d["fx"] = c.camera.fx();
        d["cx"] = c.camera.cx();
        d["cy"] = c.camera.cy();
        return d;
      });
  m.def("default_episode_config", [] { return EpisodeConfig{}; }, "The built-in settings (as the benchmarks use).");

  py::class_<EpisodeWorld>(m, "EpisodeWorld", "What every episode shares: room families, objects, the HRTF.")
      .def_static("load", &EpisodeWorld::load, py::arg("sim_config_dir") = default_dir(),
                  py::arg("families") = std::vector<std::string>{"kitchen", "study"},
                  py::call_guard<py::gil_scoped_release>())
      .def_readonly("catalog", &EpisodeWorld::catalog);

  py::class_<Episode>(m, "Episode", "One Find-Fallen episode of the embedded simulator, without DDS. "
                                   "Deterministic in (seed, index).")
      .def(py::init<const EpisodeWorld&, const EpisodeConfig&, std::uint64_t, std::size_t>(), py::arg("world"),
           py::arg("config"), py::arg("seed"), py::arg("index"), py::keep_alive<1, 2>(),
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("episode_id", [](const Episode& e) { return e.plan().episode_id; })
      .def_property_readonly("scene", &Episode::scene)
      .def_property_readonly("trial", &Episode::trial)
      .def_property_readonly("sound", [](const Episode& e) {
        auto copy = e.sound().interleaved;
        const auto frames = static_cast<py::ssize_t>(copy.size() / 2);
        return owning_array(std::move(copy), {frames, 2});
      }, "The sound at the step-0 pose (frames x 2, float32, 44.1 kHz).")
      .def_property_readonly("sample_rate", [](const Episode& e) { return e.sound().sample_rate; })
      .def_property_readonly("step", &Episode::step)
      .def_property_readonly("pose", [](const Episode& e) { return pose_dict(e.pose()); })
      .def_property_readonly("view", [](const Episode& e) { return view_arrays(e.view()); },
                             "The current RGB-D view: rgb (H x W x 3 uint8), depth (m, float32), category and instance labels.")
      .def_property_readonly("camera_pose", [](const Episode& e) {
        const auto c = e.camera();
        const auto q = c.quaternion();
        return py::make_tuple(tuple3(c.position), py::make_tuple(q.w(), q.x(), q.y(), q.z()));
      }, "((x, y, z), (qw, qx, qy, qz)) of the camera in the world (body axes x forward, y left, z up).")
      .def_property_readonly("camera_height", &Episode::camera_height, "The camera's height above the floor (m), as the torso set it.")
      .def_property_readonly("target_distance", [](const Episode& e) { return target_distance(e.pose(), e.target()); })
      .def_property_readonly("target_pixels", [](const Episode& e) { return e.view().count(kInstanceTarget); })
      .def_property_readonly("done", &Episode::done)
      .def("act",
           [](Episode& e, const py::object& a) {
             const auto action = action_from(a);
             if (e.done()) throw py::value_error("the episode is over (" + e.result().reason + "): reset it");
             Episode::StepOutcome o;
             {
               py::gil_scoped_release unlocked;
               o = e.act(action);
             }
             py::dict d;
             d["collided"] = o.collided;
             d["torso_limit"] = o.torso_limit;
             d["claim"] = o.claim;
             d["claim_succeeded"] = o.claim_succeeded;
             d["reward"] = o.reward;
             d["terminated"] = o.terminated;
             d["truncated"] = o.truncated;
             return d;
           },
           py::arg("action"),
           "Applies an action and renders the new view: {'collided', 'torso_limit', 'claim', 'claim_succeeded', 'reward', 'terminated', 'truncated'}.")
      .def_property_readonly("result", [](const Episode& e) { return result_dict(e.result()); })
      .def("abort", &Episode::abort, py::arg("reason"), "Ends the episode as a failure (the agent went silent, say).")
      .def("count_ignored", &Episode::count_ignored, py::arg("kind"),
           "Counts an action the simulator ignored (duplicate, stale_step, future_step, stale_episode, invalid) in the record.")
      .def("record", [](const Episode& e) { return to_python(e.record()); },
           "The per-episode record the simulator writes (plan, target, start, actions, path, claims, outcome).")
      .def("record_json", [](const Episode& e) { return e.record().dump(2); });
}

// The actions of a vector step: a 1-D numpy array of integers, one per
// environment (any integer dtype; floats and booleans are refused).
std::vector<std::int64_t> vector_actions(const py::object& obj, std::size_t n) {
  if (!py::isinstance<py::array>(obj))
    throw py::type_error("actions must be a numpy array of integers, got " + py::str(py::type::of(obj)).cast<std::string>());
  const auto a = obj.cast<py::array>();
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::type_error("actions must be integers (0..3), got dtype " + py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
    throw py::value_error("actions must have shape (" + std::to_string(n) + ",), one per environment, got " +
                          py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))).cast<std::string>());
  const auto as64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  return {as64.data(), as64.data() + n};
}

void bind_vector_env(py::module_& m) {
  m.def("vector_env_seed", &vector_env_seed, py::arg("seed"), py::arg("k"),
        "The seed environment K of a vector environment seeded SEED plays (seed * 1024 + k).");
  m.attr("MAX_VECTOR_ENVS") = kMaxVectorEnvs;
  m.attr("VECTOR_ENV_RESOLUTIONS") = std::vector<int>(std::begin(kVectorEnvResolutions), std::end(kVectorEnvResolutions));
  py::class_<VectorEnv>(m, "VectorEnv", "N episodes stepped together on a thread pool (sim_bridge/include/daf/sim/vector_env.hpp).")
      .def(py::init([](const EpisodeWorld& w, const EpisodeConfig& c, std::size_t envs, int threads, bool labels, std::size_t max_audio_frames) {
             VectorEnvConfig vc;
             vc.episode = c;
             vc.envs = envs;
             vc.threads = threads;
             vc.labels = labels;
             vc.max_audio_frames = max_audio_frames;
             py::gil_scoped_release unlocked;
             return std::make_unique<VectorEnv>(w, vc);
           }),
           py::arg("world"), py::arg("config"), py::arg("envs"), py::arg("threads") = 2, py::arg("labels") = false,
           py::arg("max_audio_frames") = VectorEnvConfig{}.max_audio_frames, py::keep_alive<1, 2>())
      .def("reset", &VectorEnv::reset, py::arg("seed"), py::call_guard<py::gil_scoped_release>())
      .def("step",
           [](VectorEnv& e, const py::object& actions) {
             const auto a = vector_actions(actions, e.size());
             py::gil_scoped_release unlocked;
             e.step(a.data(), a.size());
           },
           py::arg("actions"))
      .def_property_readonly("size", &VectorEnv::size)
      .def_property_readonly("width", &VectorEnv::width)
      .def_property_readonly("height", &VectorEnv::height)
      .def_property_readonly("threads", [](const VectorEnv& e) { return e.config().threads; })
      .def_property_readonly("max_audio_frames", [](const VectorEnv& e) { return e.config().max_audio_frames; })
      .def("buffers",
           [](py::object self) {
             auto& e = self.cast<VectorEnv&>();
             auto& b = const_cast<VectorEnv::Buffers&>(e.buffers());
             const py::ssize_t n = static_cast<py::ssize_t>(e.size()), h = e.height(), w = e.width();
             py::dict d;
             d["rgb"] = view_array(b.rgb.data(), {n, h, w, 3}, self);
             d["depth"] = view_array(b.depth.data(), {n, h, w}, self);
             if (e.config().labels) {
               d["category"] = view_array(b.category.data(), {n, h, w}, self);
               d["instance"] = view_array(b.instance.data(), {n, h, w}, self);
             }
             d["pose"] = view_array(b.pose.data(), {n, 3}, self);
             d["camera_height"] = view_array(b.camera_height.data(), {n}, self);
             d["audio"] = view_array(b.audio.data(), {n, static_cast<py::ssize_t>(e.config().max_audio_frames), 2}, self);
             d["audio_frames"] = view_array(b.audio_frames.data(), {n}, self);
             d["reward"] = view_array(b.reward.data(), {n}, self);
             d["terminated"] = view_array(b.terminated.data(), {n}, self);
             d["truncated"] = view_array(b.truncated.data(), {n}, self);
             d["reset_mask"] = view_array(b.reset_mask.data(), {n}, self);
             d["episode_step"] = view_array(b.episode_step.data(), {n}, self);
             d["episode_index"] = view_array(b.index.data(), {n}, self);
             d["episode_id"] = view_array(b.episode_id.data(), {n}, self);
             d["collided"] = view_array(b.collided.data(), {n}, self);
             d["torso_limit"] = view_array(b.torso_limit.data(), {n}, self);
             d["claim"] = view_array(b.claim.data(), {n}, self);
             d["claim_succeeded"] = view_array(b.claim_succeeded.data(), {n}, self);
             return d;
           },
           "numpy views of the C++ buffers (no copies): every step rewrites them in place.")
      .def("final",
           [](const VectorEnv& e, std::size_t k) {
             const auto& f = e.final_of(k);
             py::dict d = result_dict(f.result);
             d["episode_id"] = f.episode_id;
             const py::ssize_t h = e.height(), w = e.width();
             d["rgb"] = py::array_t<std::uint8_t>({h, w, py::ssize_t{3}}, f.rgb.data());
             d["depth"] = py::array_t<float>({h, w}, f.depth.data());
             d["pose"] = py::array_t<double>({py::ssize_t{3}}, f.pose);
             d["camera_height"] = f.camera_height;
             return d;
           },
           py::arg("k"), "Environment K's last ended episode: its result and last observation (copies).")
      .def("episode", &VectorEnv::episode, py::arg("k"), py::return_value_policy::reference_internal,
           "Environment K's current Episode (its record, scene, trial).");
}

}  // namespace
}  // namespace daf::python

PYBIND11_MODULE(_sim, m) {
  using namespace daf::python;
  m.doc() = "The embedded simulator (docs/python.md, docs/simulator.md).";
  m.attr("CONFIG_DIR") = default_dir();
  m.attr("DEFAULT_SOFA_FILE") = std::string(kDefaultSofaFile);
  errors_as_value_error<daf::config::ConfigError, daf::sim::AcousticsError, daf::io::IoError>();
  make_fftw_planner_thread_safe();
  bind_scenes(m);
  bind_trials(m);
  bind_rirs(m);
  bind_episodes(m);
  bind_vector_env(m);
}
