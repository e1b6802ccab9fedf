#include "daf/sim/rgbd_renderer.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace daf::sim {
namespace {

// One Embree device for the process: it is thread-safe, and its BVH builds
// stay on the calling thread ("threads=1") like the rest of the simulator.
RTCDevice device() {
  static RTCDevice d = [] {
    RTCDevice dev = rtcNewDevice("threads=1,set_affinity=0");
    if (!dev) throw std::runtime_error("embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return dev;
  }();
  return d;
}

struct VisibleSurface {
  std::uint8_t label = kLabelBackground;
  std::uint16_t instance = kInstanceRoom;
  SurfaceLook look;
  Eigen::Matrix3f to_local = Eigen::Matrix3f::Identity();  // world -> the surface's own frame
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
};

// Linear [0, 1] to 8-bit sRGB through a table of 4096 steps (a pow per
// channel and pixel cost more than the ray tracing), made once when the
// library loads rather than behind a guard checked at every call.
const std::array<std::uint8_t, 4097> kSrgbTable = [] {
  std::array<std::uint8_t, 4097> t{};
  for (int i = 0; i <= 4096; ++i) {
    const double c = i / 4096.0;
    const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(255.0 * s));
  }
  return t;
}();

// Branch-free: min/max rather than clamp's comparisons, and the index
// through int (float to size_t costs a branch for values past 2^63).
std::uint8_t to_srgb8(float linear) {
  const float x = std::min(std::max(linear, 0.0f), 1.0f);
  return kSrgbTable[static_cast<unsigned>(static_cast<int>(x * 4096.0f + 0.5f))];
}

float pow32(float x) {
  for (int i = 0; i < 5; ++i) x *= x;
  return x;
}

}  // namespace

std::size_t RgbdImage::count(std::uint16_t id) const {
  return static_cast<std::size_t>(std::count(instance.begin(), instance.end(), id));
}

SceneLook scene_look(const Scene& scene) {
  std::mt19937_64 rng(stable_seed("look:" + scene.id, 0));
  SceneLook l;
  l.floor = floor_look(scene.floor_material, rng);
  l.walls = wall_look(rng);
  l.ceiling = ceiling_look(rng);
  for (const auto& f : scene.furniture) l.furniture.push_back(furniture_look(f.type, rng));
  l.lighting = room_lighting(scene.room.size, rng);
  return l;
}

struct RgbdRenderer::Impl {
  RTCScene scene = nullptr;
  std::vector<VisibleSurface> surfaces;  // by geometry id
  Lighting lighting;

  void add(const TriangleMesh& mesh, const Eigen::Matrix3f& rot, const Eigen::Vector3f& centre, VisibleSurface s) {
    RTCGeometry g = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.vertices.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
    if (!v || !t) throw std::runtime_error("embree: cannot allocate a geometry buffer");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3f w = rot * mesh.vertices[i] + centre;
      std::copy(w.data(), w.data() + 3, v + 3 * i);
    }
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) std::copy(mesh.triangles[i].begin(), mesh.triangles[i].end(), t + 3 * i);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    s.to_local = rot.transpose();
    s.origin = centre;
    if (surfaces.size() <= id) surfaces.resize(id + 1);
    surfaces[id] = s;
  }

  // Rows [y0, y1) of the image (y0 a multiple of 4), already sized.
  void render_rows(const CameraModel& camera, const CameraPose& pose, int y0, int y1, RgbdImage& out) const {
    const int w = camera.width, h = camera.height;
    y1 = std::min(y1, h);
    const Eigen::Matrix3f R = pose.rotation.cast<float>();
    const Eigen::Vector3f org = pose.position.cast<float>();
    const float fx = static_cast<float>(camera.fx()), fy = static_cast<float>(camera.fy());
    const float cx = static_cast<float>(camera.cx()), cy = static_cast<float>(camera.cy());
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    // Raw pointers and a copy of the lighting, held in locals: stores through
    // uint8_t may alias anything, so members read in the loop would be
    // reloaded after every byte written (1 to 2 % of a frame, measured).
    std::uint8_t* const rgb = out.rgb.data();
    std::uint8_t* const category = out.category.data();
    std::uint16_t* const instance = out.instance.data();
    float* const depth = out.depth.data();
    const VisibleSurface* const surface = surfaces.data();
    const Lighting light = lighting;
    for (int ty = y0; ty < y1; ty += 4)
      for (int tx = 0; tx < w; tx += 4) {
        for (int k = 0; k < 16; ++k) {
          const int u = tx + (k & 3), v = ty + (k >> 2);
          valid[k] = u < w && v < h ? -1 : 0;
          const Eigen::Vector3f d = R * Eigen::Vector3f(1.0f, (cx - (static_cast<float>(u) + 0.5f)) / fx,
                                                        (cy - (static_cast<float>(v) + 0.5f)) / fy);
          rh.ray.org_x[k] = org.x();
          rh.ray.org_y[k] = org.y();
          rh.ray.org_z[k] = org.z();
          rh.ray.dir_x[k] = d.x();
          rh.ray.dir_y[k] = d.y();
          rh.ray.dir_z[k] = d.z();
          rh.ray.tnear[k] = 0.0f;
          rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
          rh.ray.time[k] = 0.0f;
          rh.ray.mask[k] = 0xFFFFFFFFu;
          rh.ray.id[k] = 0;
          rh.ray.flags[k] = 0;
          rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &ctx, &rh);
        for (int k = 0; k < 16; ++k) {
          if (!valid[k]) continue;
          const auto i = static_cast<std::size_t>(ty + (k >> 2)) * static_cast<std::size_t>(w) + static_cast<std::size_t>(tx + (k & 3));
          const unsigned g = rh.hit.geomID[k];
          if (g == RTC_INVALID_GEOMETRY_ID) {
            depth[i] = 0;
            category[i] = kLabelBackground;
            instance[i] = kInstanceRoom;
            rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 0;
            continue;
          }
          const float t = rh.ray.tfar[k];
          const VisibleSurface& s = surface[g];
          const Eigen::Vector3f dir(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          const Eigen::Vector3f c = shade(light, s, org + t * dir, {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, dir, camera.textured);
          depth[i] = t;  // the body direction's forward component is 1
          category[i] = s.label;
          instance[i] = s.instance;
          const std::uint8_t r8 = to_srgb8(c[0]), g8 = to_srgb8(c[1]), b8 = to_srgb8(c[2]);
          rgb[3 * i] = r8;
          rgb[3 * i + 1] = g8;
          rgb[3 * i + 2] = b8;
        }
      }
  }

  static Eigen::Vector3f shade(const Lighting& lighting, const VisibleSurface& s, const Eigen::Vector3f& p, Eigen::Vector3f n,
                               const Eigen::Vector3f& dir, bool textured) {
    n.normalize();
    if (n.dot(dir) > 0) n = -n;
    const Rgb a = textured ? albedo(s.look, s.to_local * (p - s.origin)) : s.look.base;
    Eigen::Vector3f to_light = lighting.light - p;
    const float d2 = std::max(to_light.squaredNorm(), 0.05f);
    to_light /= std::sqrt(d2);
    const float diffuse = lighting.intensity * std::max(0.0f, n.dot(to_light)) / d2;
    float spec = 0;
    if (s.look.shininess > 0) {
      const Eigen::Vector3f half = (to_light - dir.normalized()).normalized();
      spec = s.look.shininess * lighting.intensity * pow32(std::max(0.0f, n.dot(half))) / d2;
    }
    return (a * (lighting.ambient + diffuse) + Eigen::Vector3f::Constant(0.5f * spec)).cwiseProduct(lighting.colour);
  }
};

RgbdRenderer::RgbdRenderer(const Scene& scene, const std::vector<RenderObject>& objects, const SceneLook& look)
    : impl_(std::make_unique<Impl>()) {
  if (look.furniture.size() != scene.furniture.size()) throw std::invalid_argument("scene look: one look per piece of furniture");
  impl_->scene = rtcNewScene(device());
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  impl_->lighting = look.lighting;
  const Eigen::Vector3f size = scene.room.size.cast<float>();
  const auto I = Eigen::Matrix3f::Identity();
  const Eigen::Vector3f o = Eigen::Vector3f::Zero();
  auto room_surface = [](const SurfaceLook& l) {
    VisibleSurface s;
    s.look = l;
    return s;
  };
  TriangleMesh floor, ceiling, walls;
  auto quad = [](TriangleMesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
    const auto n = static_cast<unsigned>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c, d});
    m.triangles.push_back({n, n + 1, n + 2});
    m.triangles.push_back({n, n + 2, n + 3});
  };
  quad(floor, {0, 0, 0}, {size.x(), 0, 0}, {size.x(), size.y(), 0}, {0, size.y(), 0});
  quad(ceiling, {0, 0, size.z()}, {0, size.y(), size.z()}, {size.x(), size.y(), size.z()}, {size.x(), 0, size.z()});
  quad(walls, {0, 0, 0}, {0, 0, size.z()}, {size.x(), 0, size.z()}, {size.x(), 0, 0});
  quad(walls, {0, size.y(), 0}, {size.x(), size.y(), 0}, {size.x(), size.y(), size.z()}, {0, size.y(), size.z()});
  quad(walls, {0, 0, 0}, {0, size.y(), 0}, {0, size.y(), size.z()}, {0, 0, size.z()});
  quad(walls, {size.x(), 0, 0}, {size.x(), 0, size.z()}, {size.x(), size.y(), size.z()}, {size.x(), size.y(), 0});
  impl_->add(floor, I, o, room_surface(look.floor));
  impl_->add(ceiling, I, o, room_surface(look.ceiling));
  impl_->add(walls, I, o, room_surface(look.walls));
  for (std::size_t i = 0; i < scene.furniture.size(); ++i) {
    const auto& f = scene.furniture[i];
    VisibleSurface s;
    s.label = kLabelFurniture;
    s.instance = static_cast<std::uint16_t>(kInstanceFirstFurniture + i);
    s.look = look.furniture[i];
    impl_->add(box_mesh({static_cast<float>(f.min.x()), static_cast<float>(f.min.y()), 0},
                        {static_cast<float>(f.max.x()), static_cast<float>(f.max.y()), static_cast<float>(f.height)}),
               I, o, s);
  }
  for (const auto& obj : objects) {
    if (obj.category < 0 || obj.category >= kNumCategories) throw std::invalid_argument("render object: category out of range");
    VisibleSurface s;
    s.label = static_cast<std::uint8_t>(kLabelFirstCategory + obj.category);
    s.instance = obj.instance;
    const Eigen::Matrix3f rot = Eigen::AngleAxisf(static_cast<float>(obj.yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const Eigen::Vector3f at(static_cast<float>(obj.position.x()), static_cast<float>(obj.position.y()), 0);
    const ObjectShape shape = obj.shape ? *obj.shape : primitive_shape(Shape::Box, obj.extent);
    // One geometry per tone: a brush's forty tufts are one mesh to Embree.
    for (const Tone tone : {Tone::Body, Tone::Accent, Tone::Dark, Tone::Light}) {
      TriangleMesh merged;
      for (const auto& part : shape.parts)
        if (part.tone == tone) merged.append(part.mesh);
      if (merged.triangles.empty()) continue;
      s.look = tone_look(obj.look, tone);
      impl_->add(merged, rot, at, s);
    }
  }
  rtcCommitScene(impl_->scene);
  if (const auto err = rtcGetDeviceError(device()); err != RTC_ERROR_NONE)
    throw std::runtime_error("embree: scene build failed (error " + std::to_string(err) + ")");
}

RgbdRenderer::~RgbdRenderer() {
  if (impl_ && impl_->scene) rtcReleaseScene(impl_->scene);
}

RgbdImage RgbdRenderer::render(const CameraModel& camera, const CameraPose& pose) const {
  RgbdImage img;
  render(camera, pose, img);
  return img;
}

void RgbdRenderer::render(const CameraModel& camera, const CameraPose& pose, RgbdImage& out, int threads) const {
  if (threads < 1) throw std::invalid_argument("render: threads must be at least 1, got " + std::to_string(threads));
  if (threads == 1) return render(camera, pose, out, nullptr);
  WorkerPool pool(threads);
  render(camera, pose, out, &pool);
}

void RgbdRenderer::render(const CameraModel& camera, const CameraPose& pose, RgbdImage& out, WorkerPool* pool) const {
  camera.validate();
  const int w = camera.width, h = camera.height;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.width = w;
  out.height = h;
  out.rgb.resize(3 * n);
  out.depth.resize(n);
  out.category.resize(n);
  out.instance.resize(n);
  // Pixels are independent: bands of 4-row tiles, one band a thread, give
  // the same image for any thread count.
  const int threads = pool ? pool->threads() : 1;
  const int bands = std::min(threads, (h + 3) / 4);
  const int tiles_per_band = ((h + 3) / 4 + bands - 1) / bands;
  auto band = [&](std::size_t b) {
    const int y0 = 4 * static_cast<int>(b) * tiles_per_band;
    impl_->render_rows(camera, pose, y0, y0 + 4 * tiles_per_band, out);
  };
  if (pool)
    pool->run(static_cast<std::size_t>(bands), band);
  else
    band(0);
}

int RgbdRenderer::first_hit(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  const Eigen::Vector3f o = from.cast<float>(), d = (to - from).cast<float>();
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = 1e-4f;
  rh.ray.tfar = 1.0f - 1e-4f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1;
  return impl_->surfaces[rh.hit.geomID].instance;
}

}  // namespace daf::sim
