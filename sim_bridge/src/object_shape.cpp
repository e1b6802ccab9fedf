#include "daf/sim/object_shape.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

namespace daf::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;
using Path = std::vector<V2>;
constexpr float kPi = static_cast<float>(M_PI);

Eigen::Affine3f shift(float x, float y, float z) { return Eigen::Affine3f(Eigen::Translation3f(x, y, z)); }
Eigen::Affine3f turn(float angle, const V3& axis) { return Eigen::Affine3f(Eigen::AngleAxisf(angle, axis)); }
Eigen::Affine3f scaling(const V3& k) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.scale(k);
  return m;
}
// (a, b, c) -> (a, c, b): an outline drawn in the x-z plane, extruded along y.
Eigen::Affine3f xz_plane() {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.linear() << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  return m;
}

// A smooth (r, z) curve through `knots`, each span eased by a half cosine so
// the radius changes without kinks at the knots.
Path eased(const Path& knots, int per_span = 4) {
  Path p{knots.front()};
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    for (int k = 1; k <= per_span; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(per_span);
      const float e = 0.5f - 0.5f * std::cos(kPi * t);
      p.emplace_back(knots[i].x() + (knots[i + 1].x() - knots[i].x()) * e, knots[i].y() + (knots[i + 1].y() - knots[i].y()) * t);
    }
  return p;
}

Path rounded_rect(float length, float width, float radius, int per_corner = 4) {
  radius = std::min(radius, 0.49f * std::min(length, width));
  const float hx = 0.5f * length - radius, hy = 0.5f * width - radius;
  Path p;
  const V2 corners[4] = {{hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}};
  for (int c = 0; c < 4; ++c) {
    const auto a = arc(corners[c], radius, -0.5f * kPi + 0.5f * kPi * static_cast<float>(c), 0.5f * kPi * static_cast<float>(c), per_corner);
    p.insert(p.end(), a.begin(), a.end());
  }
  return p;
}

Path ellipse(float half_x, float half_y, int n = 20) {
  Path p;
  for (int k = 0; k < n; ++k) {
    const float a = 2 * kPi * static_cast<float>(k) / static_cast<float>(n);
    p.emplace_back(half_x * std::cos(a), half_y * std::sin(a));
  }
  return p;
}

// A solid cylinder of radius r from z0 to z1 about the z axis.
TriangleMesh rod(float r, float z0, float z1, int segments = 16) {
  return lathe_mesh({{0, z0}, {r, z0}, {r, z1}, {0, z1}}, segments);
}

// The radius of a vessel's outer (r, z) profile at height z (its side is
// single-valued in z above the bottom).
float radius_at(const Path& outer, float z) {
  for (std::size_t i = 1; i < outer.size(); ++i) {
    const V2 &a = outer[i - 1], &c = outer[i];
    if (c.y() > a.y() && z >= a.y() && z <= c.y()) return a.x() + (c.x() - a.x()) * (z - a.y()) / (c.y() - a.y());
  }
  return outer.back().x();
}

// A C-shaped handle on a vessel's side, in the x-z plane, `thick` wide in y:
// a half ring of outer radius ro and inner ri centred at height zc, whose
// ends run on as straight stubs into the vessel's wall, sunk half a wall
// deep (a sliver of overlap) wherever the side is at that height.
TriangleMesh handle(const Path& outer, float wall, float zc, float ro, float ri, float thick) {
  const float x_low = radius_at(outer, zc - 0.5f * (ro + ri)) - 0.5f * wall;
  const float x_high = radius_at(outer, zc + 0.5f * (ro + ri)) - 0.5f * wall;
  const float cx = std::max(x_low, x_high) + 0.25f * wall;
  Path p{{x_low, zc - ro}};
  const Path out = arc({cx, zc}, ro, -0.5f * kPi, 0.5f * kPi, 12);
  const Path in = arc({cx, zc}, ri, 0.5f * kPi, -0.5f * kPi, 12);
  p.insert(p.end(), out.begin(), out.end());
  p.emplace_back(x_high, zc + ro);
  p.emplace_back(x_high, zc + ri);
  p.insert(p.end(), in.begin(), in.end());
  p.emplace_back(x_low, zc - ri);
  TriangleMesh m = extrusion_mesh(p, -0.5f * thick, 0.5f * thick);
  m.transform(xz_plane());
  return m;
}

enum class Pose { Upright, Side, UpsideDown, Flat };

class Builder {
 public:
  Builder(float size, std::uint64_t seed) : s(size), rng_(seed) {}

  const float s;  // the largest dimension asked for, m
  float u(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  void add(TriangleMesh m, Tone tone = Tone::Body, const Eigen::Affine3f& to = Eigen::Affine3f::Identity()) {
    m.transform(to);
    shape_.parts.push_back({std::move(m), tone});
  }
  // A hollow inside another part: the same solid turned inside out, so its
  // volume counts negative (never seen: it is enclosed).
  void cavity(TriangleMesh m) {
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
    shape_.parts.push_back({std::move(m), Tone::Body});
  }

  // Settles the shape: the pose, then centred, on the floor, the footprint's
  // longer side along x, and scaled so its largest dimension is s.
  ObjectShape rest(Pose pose) {
    Eigen::Affine3f to = Eigen::Affine3f::Identity();
    if (pose == Pose::Side) to = turn(u(-kPi, kPi), V3::UnitX()) * turn(0.5f * kPi, V3::UnitY());
    if (pose == Pose::UpsideDown) to = turn(kPi, V3::UnitX());
    if (pose == Pose::Flat) to = turn(0.5f * kPi, V3::UnitX());
    apply(to);
    const Eigen::AlignedBox3f b = bounds();
    if (b.sizes().y() > b.sizes().x()) apply(turn(0.5f * kPi, V3::UnitZ()));
    const Eigen::AlignedBox3f c = bounds();
    const V3 centre(c.center().x(), c.center().y(), c.min().z());
    apply(scaling(V3::Constant(s / c.sizes().maxCoeff())) * shift(-centre.x(), -centre.y(), -centre.z()));
    return std::move(shape_);
  }

 private:
  std::mt19937_64 rng_;
  ObjectShape shape_;

  void apply(const Eigen::Affine3f& to) {
    for (auto& p : shape_.parts) p.mesh.transform(to);
  }
  Eigen::AlignedBox3f bounds() const {
    Eigen::AlignedBox3f b;
    for (const auto& p : shape_.parts) b.extend(p.mesh.bounds());
    return b;
  }
};

// Each builder draws its instance in its own frame (upright, z up), sized
// near b.s; rest() scales it to exactly s.

ObjectShape bookend(Builder& b) {
  const float h = b.s, d = b.s * b.u(0.6f, 0.85f), t = b.s * b.u(0.04f, 0.08f), w = b.s * b.u(0.55f, 0.8f);
  TriangleMesh m = extrusion_mesh({{0, 0}, {d, 0}, {d, t}, {t, t}, {t, h}, {0, h}}, 0, w);
  b.add(std::move(m), Tone::Body, xz_plane());
  return b.rest(b.chance(0.8) ? Pose::Upright : Pose::Side);
}

ObjectShape bottle(Builder& b) {
  const float h = b.s, r = h * b.u(0.13f, 0.17f), neck = r * b.u(0.3f, 0.42f);
  const float body = h * b.u(0.55f, 0.68f), shoulder = h * b.u(0.74f, 0.82f), lip = 0.04f * h;
  Path outer{{0, 0}, {0.9f * r, 0}, {r, 0.03f * h}};
  const Path curve = eased({{r, body}, {neck, shoulder}});
  outer.insert(outer.end(), curve.begin(), curve.end());
  outer.emplace_back(neck, h);
  b.add(lathe_mesh(vessel_profile(outer, 0.011f * h), 24));
  b.add(lathe_mesh({{neck, h - lip}, {1.15f * neck, h - lip}, {1.15f * neck, h}, {neck, h}}, 24));  // the lip, round the neck
  return b.rest(b.chance(0.75) ? Pose::Side : Pose::Upright);
}

ObjectShape bottle_cork(Builder& b) {
  const float l = b.s, r = l * b.u(0.27f, 0.33f), top = r * b.u(0.85f, 0.98f);
  b.add(lathe_mesh({{0, 0}, {top, 0}, {r, l}, {0, l}}, 16));
  if (b.chance(0.3)) {  // a stopper: a wider cap on the cork
    const float cap = r * b.u(1.25f, 1.5f), ch = l * b.u(0.15f, 0.25f);
    b.add(rod(cap, l, l + ch), Tone::Accent);
  }
  return b.rest(b.chance(0.7) ? Pose::Side : Pose::Upright);
}

ObjectShape bowl(Builder& b) {
  const float rim = 0.5f * b.s, h = b.s * b.u(0.3f, 0.45f), foot = rim * b.u(0.4f, 0.55f);
  Path outer{{0, 0}, {foot, 0}};
  for (int k = 1; k <= 8; ++k) {
    const float t = 0.5f * kPi * static_cast<float>(k) / 8;
    outer.emplace_back(foot + (rim - foot) * std::sin(t), h * (1 - std::cos(t)));
  }
  b.add(lathe_mesh(vessel_profile(outer, 0.03f * b.s), 28));
  return b.rest(b.chance(0.85) ? Pose::Upright : Pose::UpsideDown);
}

ObjectShape box(Builder& b) {
  const float l = b.s, w = b.s * b.u(0.5f, 0.85f), h = b.s * b.u(0.35f, 0.7f), wall = 0.012f * b.s;
  b.add(box_mesh({-l / 2, -w / 2, 0}, {l / 2, w / 2, h}));
  b.cavity(box_mesh({-l / 2 + wall, -w / 2 + wall, wall}, {l / 2 - wall, w / 2 - wall, h - wall}));
  if (b.chance(0.5)) {  // a lid: a plate on top and a skirt round the body's top
    const float skirt = h * b.u(0.15f, 0.3f), lw = l / 2 + wall, ww = w / 2 + wall;
    b.add(box_mesh({-lw, -ww, h}, {lw, ww, h + wall}), Tone::Accent);
    b.add(box_mesh({-lw, -ww, h - skirt}, {-l / 2, ww, h}), Tone::Accent);
    b.add(box_mesh({l / 2, -ww, h - skirt}, {lw, ww, h}), Tone::Accent);
    b.add(box_mesh({-l / 2, -ww, h - skirt}, {l / 2, -w / 2, h}), Tone::Accent);
    b.add(box_mesh({-l / 2, w / 2, h - skirt}, {l / 2, ww, h}), Tone::Accent);
  } else {  // a strip of tape over the closed flaps
    const float tape = w * b.u(0.12f, 0.2f);
    b.add(box_mesh({-l / 2, -tape / 2, h}, {l / 2, tape / 2, h + 0.002f * b.s}), Tone::Light);
  }
  return b.rest(Pose::Upright);
}

ObjectShape calculator(Builder& b) {
  const float l = b.s, w = b.s * b.u(0.5f, 0.62f), t = b.s * b.u(0.05f, 0.09f), key = 0.015f * b.s;
  b.add(extrusion_mesh(rounded_rect(l, w, 0.06f * w), 0, t));
  b.add(box_mesh({0.12f * l, -0.38f * w, t}, {0.42f * l, 0.38f * w, t + 0.01f * b.s}), Tone::Dark);
  const int cols = 4 + b.pick(2), rows = 5 + b.pick(2);
  const float x0 = -0.44f * l, x1 = 0.06f * l, px = (x1 - x0) / static_cast<float>(rows), py = 0.84f * w / static_cast<float>(cols);
  const Tone keys = b.chance(0.5) ? Tone::Light : Tone::Accent;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const float x = x0 + px * (static_cast<float>(i) + 0.5f), y = -0.42f * w + py * (static_cast<float>(j) + 0.5f);
      b.add(box_mesh({x - 0.35f * px, y - 0.35f * py, t}, {x + 0.35f * px, y + 0.35f * py, t + key}), keys);
    }
  return b.rest(Pose::Upright);
}

ObjectShape candle(Builder& b) {
  const bool pillar = b.chance(0.4);
  const float h = b.s, r = h * (pillar ? b.u(0.25f, 0.4f) : b.u(0.07f, 0.11f)), e = 0.15f * r;
  b.add(lathe_mesh({{0, 0}, {r, 0}, {r, h - e}, {r - e, h}, {0, h}}, pillar ? 28 : 16));
  b.add(rod(std::max(0.004f * h, 0.05f * r), h, h + 0.06f * h, 8), Tone::Dark);  // the wick
  return b.rest(pillar ? (b.chance(0.7) ? Pose::Upright : Pose::Side) : (b.chance(0.8) ? Pose::Side : Pose::Upright));
}

ObjectShape clothesbrush(Builder& b) {
  const float l = b.s, w = b.s * b.u(0.25f, 0.35f), t = b.s * b.u(0.08f, 0.12f);
  const bool handled = b.chance(0.5);
  const float head = handled ? 0.6f * l : l;
  b.add(extrusion_mesh(rounded_rect(head, w, 0.3f * w), 0, t), Tone::Body, shift(0.5f * (l - head), 0, 0));
  if (handled) b.add(extrusion_mesh(rounded_rect(l - head + 0.02f * l, 0.35f * w, 0.15f * w), 0, 0.8f * t), Tone::Body,
                     shift(-0.5f * head + 0.01f * l, 0, 0.1f * t));
  const int rows = 3 + b.pick(2), cols = 7 + b.pick(4);
  const float x0 = 0.5f * (l - head) - 0.45f * head, px = 0.9f * head / static_cast<float>(cols), py = 0.85f * w / static_cast<float>(rows);
  const float bristle = b.s * b.u(0.06f, 0.1f);
  const Tone tone = b.chance(0.5) ? Tone::Light : Tone::Dark;
  for (int i = 0; i < cols; ++i)
    for (int j = 0; j < rows; ++j) {
      const float x = x0 + px * (static_cast<float>(i) + 0.5f), y = -0.425f * w + py * (static_cast<float>(j) + 0.5f);
      b.add(box_mesh({x - 0.3f * px, y - 0.3f * py, t}, {x + 0.3f * px, y + 0.3f * py, t + bristle}), tone);
    }
  return b.rest(b.chance(0.5) ? Pose::Upright : Pose::UpsideDown);
}

ObjectShape coaster(Builder& b) {
  const float t = b.s * b.u(0.05f, 0.08f);
  if (b.chance(0.65)) {  // round, with a raised rim
    const float r = 0.5f * b.s, rim = r * b.u(0.06f, 0.12f);
    b.add(lathe_mesh({{0, 0}, {r, 0}, {r, t}, {r - rim, t}, {r - rim, 0.7f * t}, {0, 0.7f * t}}, 32));
  } else {  // square, on a cork backing
    b.add(extrusion_mesh(rounded_rect(b.s, b.s, 0.1f * b.s), 0, 0.25f * t), Tone::Accent);
    b.add(extrusion_mesh(rounded_rect(b.s, b.s, 0.1f * b.s), 0.25f * t, t));
  }
  return b.rest(Pose::Upright);
}

ObjectShape cup(Builder& b) {
  const float h = b.s * b.u(0.8f, 1.0f), r = h * b.u(0.38f, 0.5f), base = r * b.u(0.78f, 1.0f), wall = 0.08f * r;
  const Path outer = eased({{0, 0}, {base, 0}, {r, h}}, 3);
  b.add(lathe_mesh(vessel_profile(outer, wall), 28));
  if (b.chance(0.8)) {
    const float ro = h * b.u(0.25f, 0.32f), ri = ro * b.u(0.62f, 0.72f);
    b.add(handle(outer, wall, h * b.u(0.48f, 0.58f), ro, ri, 0.3f * ro));
  }
  return b.rest(b.chance(0.6) ? Pose::Upright : Pose::Side);
}

ObjectShape flashlight_battery(Builder& b) {
  const float l = b.s, r = 0.5f * l * (b.chance(0.6) ? b.u(0.27f, 0.3f) : b.u(0.5f, 0.56f)), band = l * b.u(0.5f, 0.7f);
  const float nub = 0.035f * l, body = l - nub;
  b.add(lathe_mesh({{0, 0}, {0.92f * r, 0}, {r, 0.02f * l}, {r, band}, {0, band}}, 20));
  b.add(lathe_mesh({{0, band}, {r, band}, {r, body - 0.02f * l}, {0.92f * r, body}, {0, body}}, 20), Tone::Accent);
  b.add(rod(0.35f * r, body, l, 12), Tone::Light);
  return b.rest(b.chance(0.9) ? Pose::Side : Pose::Upright);
}

ObjectShape fork(Builder& b) {
  const float l = b.s, t = std::max(0.0015f, 0.012f * l), end = l * b.u(0.1f, 0.14f), neck = l * b.u(0.045f, 0.06f);
  const float head = l * b.u(0.12f, 0.16f), head_len = l * b.u(0.28f, 0.34f), x0 = -0.5f * l, xh = 0.5f * l - head_len;
  const int tines = b.chance(0.8) ? 4 : 3;
  const float slot_depth = head_len * b.u(0.5f, 0.62f), tine = head / static_cast<float>(tines) * b.u(0.5f, 0.65f);
  const float slot = (head - tine * static_cast<float>(tines)) / static_cast<float>(tines - 1), tip = 0.5f * l;
  Path p{{x0, -0.5f * end}, {xh - 0.25f * head_len, -0.5f * neck}, {xh, -0.5f * head}};
  float y = -0.5f * head;
  for (int k = 0; k < tines; ++k) {
    p.emplace_back(tip, y);
    p.emplace_back(tip, y + tine);
    y += tine;
    if (k + 1 == tines) break;
    p.emplace_back(tip - slot_depth, y);
    p.emplace_back(tip - slot_depth, y + slot);
    y += slot;
  }
  p.insert(p.end(), {{xh, 0.5f * head}, {xh - 0.25f * head_len, 0.5f * neck}, {x0, 0.5f * end}});
  b.add(extrusion_mesh(p, 0, t));
  return b.rest(Pose::Upright);
}

ObjectShape golf_ball(Builder& b) {
  const float r = 0.5f * b.s;
  b.add(lathe_mesh(arc({0, r}, r, -0.5f * kPi, 0.5f * kPi, 16), 32));
  return b.rest(Pose::Upright);
}

ObjectShape headphone(Builder& b) {
  const float ro = 0.5f * b.s, band = b.s * b.u(0.04f, 0.07f), ri = ro - band, width = b.s * b.u(0.06f, 0.1f);
  const float a0 = -b.u(0.15f, 0.3f), cup_r = b.s * b.u(0.15f, 0.2f), cup_d = b.s * b.u(0.09f, 0.13f);
  Path p = arc({0, 0}, ro, a0, kPi - a0, 24);
  const Path in = arc({0, 0}, ri, kPi - a0, a0, 24);
  p.insert(p.end(), in.begin(), in.end());
  TriangleMesh m = extrusion_mesh(p, -0.5f * width, 0.5f * width);
  b.add(std::move(m), Tone::Body, xz_plane());
  // An ear cup under each end of the band (their tops meet the band's end),
  // its cushion facing the other.
  const float x = ri * std::cos(a0) - 0.5f * cup_d, z = ri * std::sin(a0) - 0.7f * cup_r;
  for (int side : {-1, 1}) {
    const Eigen::Affine3f at = shift(static_cast<float>(side) * x, 0, z) * turn(static_cast<float>(side) * 0.5f * kPi, V3::UnitY());
    b.add(rod(cup_r, -0.5f * cup_d, 0.2f * cup_d, 20), Tone::Body, at);
    b.add(rod(0.9f * cup_r, -0.85f * cup_d, -0.5f * cup_d, 20), Tone::Dark, at);
  }
  return b.rest(Pose::Flat);
}

ObjectShape ipod(Builder& b) {
  const float l = b.s, w = b.s * b.u(0.55f, 0.62f), t = b.s * b.u(0.07f, 0.12f), skin = 0.006f * b.s;
  b.add(extrusion_mesh(rounded_rect(l, w, 0.12f * w), 0, t));
  if (b.chance(0.7)) {  // a classic: screen above a click wheel
    b.add(box_mesh({0.02f * l, -0.4f * w, t}, {0.45f * l, 0.4f * w, t + skin}), Tone::Dark);
    b.add(lathe_mesh({{0, t}, {0.34f * w, t}, {0.34f * w, t + skin}, {0, t + skin}}, 24), Tone::Light, shift(-0.24f * l, 0, 0));
  } else {  // all screen
    b.add(box_mesh({-0.42f * l, -0.42f * w, t}, {0.42f * l, 0.42f * w, t + skin}), Tone::Dark);
  }
  return b.rest(Pose::Upright);
}

ObjectShape jug(Builder& b) {
  const float h = b.s, belly = h * b.u(0.26f, 0.34f), base = belly * b.u(0.7f, 0.85f), neck = belly * b.u(0.6f, 0.8f);
  const float zb = h * b.u(0.3f, 0.45f), zn = h * b.u(0.75f, 0.85f), wall = 0.02f * h;
  const Path outer = eased({{0, 0}, {base, 0}, {belly, zb}, {neck, zn}, {1.12f * neck, h}}, 4);
  b.add(lathe_mesh(vessel_profile(outer, wall), 28));
  const float ro = 0.5f * (zn - zb) * b.u(0.9f, 1.1f);
  b.add(handle(outer, wall, 0.5f * (zb + zn), ro, 0.68f * ro, 0.25f * ro));
  return b.rest(b.chance(0.8) ? Pose::Upright : Pose::Side);
}

ObjectShape key(Builder& b) {
  const float l = b.s, bow = l * b.u(0.16f, 0.22f), hole = bow * b.u(0.3f, 0.4f), t = 0.035f * l, blade = l * b.u(0.14f, 0.2f);
  b.add(lathe_mesh({{hole, 0}, {bow, 0}, {bow, t}, {hole, t}}, 24));
  // The blade starts just inside the bow's rim (a sliver of overlap) and
  // carries 4 to 6 teeth on its lower edge.
  const float x0 = bow * 0.92f, x1 = l - bow;
  const int teeth = 4 + b.pick(3);
  Path p{{x0, -0.5f * blade}};
  const float pitch = 0.75f * (x1 - x0) / static_cast<float>(teeth);
  for (int k = 0; k < teeth; ++k) {
    const float x = x0 + 0.2f * (x1 - x0) + pitch * static_cast<float>(k), depth = blade * b.u(0.2f, 0.55f);
    p.emplace_back(x, -0.5f * blade);
    p.emplace_back(x + 0.5f * pitch, -0.5f * blade - depth);
  }
  p.insert(p.end(), {{x1 - 0.05f * l, -0.5f * blade}, {x1, 0}, {x1, 0.5f * blade}, {x0, 0.5f * blade}});
  b.add(extrusion_mesh(p, 0, t));
  return b.rest(Pose::Upright);
}

ObjectShape kitchen_utensil(Builder& b) {
  const float l = b.s;
  const int kind = b.pick(3);
  if (kind == 0) {  // a spatula: a handle and a flat blade
    const float hl = l * b.u(0.55f, 0.65f), ht = 0.04f * l, bt = 0.01f * l, bw = l * b.u(0.18f, 0.26f);
    b.add(extrusion_mesh(rounded_rect(hl, 0.08f * l, 0.03f * l), 0, ht), Tone::Accent, shift(-0.5f * l + 0.5f * hl, 0, 0));
    const float x0 = -0.5f * l + hl;
    b.add(extrusion_mesh({{x0, -0.04f * l}, {0.5f * l, -0.5f * bw}, {0.5f * l, 0.5f * bw}, {x0, 0.04f * l}}, 0, bt));
  } else if (kind == 1) {  // a ladle: a hemispherical bowl, its handle leaning on the rim
    const float r = l * b.u(0.12f, 0.16f), wall = 0.012f * l;
    Path outer{{0, 0}};
    for (int k = 1; k <= 8; ++k) {
      const float a = 0.5f * kPi * static_cast<float>(k) / 8;
      outer.emplace_back(r * std::sin(a), r * (1 - std::cos(a)));
    }
    b.add(lathe_mesh(vessel_profile(outer, wall), 24), Tone::Body, shift(0.5f * l - r, 0, 0));
    const float hl = l - 2 * r, lean = std::atan2(r - 0.015f * l, hl);
    b.add(box_mesh({-hl, -0.03f * l, 0}, {0, 0.03f * l, 0.015f * l}), Tone::Body,
          shift(0.5f * l - 2 * r + 0.5f * wall, 0, r - 0.015f * l) * turn(-lean, V3::UnitY()));
  } else {  // a wooden spoon: a rod and a flat oval head
    const float hl = l * b.u(0.6f, 0.7f), t = 0.035f * l;
    b.add(extrusion_mesh(rounded_rect(hl + 0.02f * l, 0.06f * l, 0.03f * l), 0, t), Tone::Body, shift(-0.5f * l + 0.5f * hl, 0, 0));
    const float head = l - hl;
    b.add(extrusion_mesh(ellipse(0.5f * head, head * b.u(0.3f, 0.4f)), 0, t), Tone::Body, shift(0.5f * l - 0.5f * head + 0.01f * l, 0, 0));
  }
  return b.rest(Pose::Upright);
}

ObjectShape knife(Builder& b) {
  const float l = b.s, blade = l * b.u(0.55f, 0.65f), hb = l * b.u(0.08f, 0.15f), tb = 0.007f * l;
  const float th = l * b.u(0.04f, 0.06f), hh = hb * b.u(0.6f, 0.8f), x0 = -0.5f * l + (l - blade);
  Path p{{x0, -0.5f * hb}, {x0 + 0.5f * blade, -0.5f * hb}};
  for (int k = 1; k <= 6; ++k) {
    const float q = static_cast<float>(k) / 6;
    p.emplace_back(x0 + 0.5f * blade * (1 + q), -0.5f * hb + 0.9f * hb * q * q);
  }
  p.insert(p.end(), {{x0 + 0.92f * blade, 0.5f * hb}, {x0, 0.5f * hb}});
  b.add(extrusion_mesh(p, 0.5f * (th - tb), 0.5f * (th + tb)));  // the blade, at the handle's mid-plane
  b.add(extrusion_mesh(rounded_rect(l - blade, hh, 0.4f * hh), 0, th), Tone::Accent, shift(-0.5f * blade, 0, 0));
  return b.rest(Pose::Upright);
}

ObjectShape pen(Builder& b) {
  const float l = b.s, r = l * b.u(0.035f, 0.05f), tip = 0.12f * l, cap = l * b.u(0.2f, 0.3f);
  b.add(lathe_mesh({{0, 0}, {0.2f * r, 0}, {r, tip}, {0, tip}}, 16), Tone::Light);
  b.add(rod(r, tip, l - cap), Tone::Body);
  b.add(lathe_mesh({{0, l - cap}, {1.08f * r, l - cap}, {1.08f * r, l - 0.01f * l}, {0.8f * r, l}, {0, l}}, 16), Tone::Accent);
  b.add(box_mesh({1.08f * r, -0.18f * r, l - 0.9f * cap}, {1.38f * r, 0.18f * r, l - 0.05f * cap}), Tone::Accent);  // the clip
  return b.rest(Pose::Side);
}

ObjectShape pepper_mill(Builder& b) {
  const float h = b.s, base = h * b.u(0.15f, 0.2f), waist = base * b.u(0.65f, 0.85f), head = base * b.u(0.9f, 1.05f);
  const float zw = h * b.u(0.3f, 0.4f), zs = h * b.u(0.7f, 0.78f), split = 0.5f * (zw + zs), top = 0.93f * h;
  const Path lower = eased({{base, 0}, {waist, zw}, {0.5f * (waist + head), split}}, 4);
  Path lo{{0, 0}};
  lo.insert(lo.end(), lower.begin(), lower.end());
  lo.emplace_back(0, split);
  b.add(lathe_mesh(lo, 24));
  const Path upper = eased({{0.5f * (waist + head), split}, {head, zs}, {0.55f * base, top}}, 4);
  Path up{{0, split}};
  up.insert(up.end(), upper.begin(), upper.end());
  up.emplace_back(0, top);
  b.add(lathe_mesh(up, 24), b.chance(0.5) ? Tone::Body : Tone::Accent);
  Path knob{{0, top}};
  const Path dome = arc({0, top}, 0.07f * h, 0, 0.5f * kPi, 6);
  knob.insert(knob.end(), dome.begin(), dome.end());
  b.add(lathe_mesh(knob, 12), Tone::Light);  // the knob
  b.cavity(rod(0.6f * waist, 0.1f * h, zs - 0.05f * h));  // the peppercorns' chamber
  return b.rest(b.chance(0.6) ? Pose::Upright : Pose::Side);
}

ObjectShape shirt_button(Builder& b) {
  const float r = 0.5f * b.s, t = b.s * b.u(0.15f, 0.22f), dish = 0.7f * t;
  b.add(lathe_mesh({{0, 0}, {r, 0}, {r, 0.7f * t}, {0.9f * r, t}, {0.75f * r, t}, {0.7f * r, dish}, {0, dish}}, 24));
  const int holes = b.chance(0.5) ? 2 : 4;  // drawn as dark spots: the mesh has no holes
  for (int k = 0; k < holes; ++k) {
    const float a = 2 * kPi * static_cast<float>(k) / static_cast<float>(holes);
    b.add(rod(0.1f * r, dish, dish + 0.01f * t, 8), Tone::Dark, shift(0.3f * r * std::cos(a), 0.3f * r * std::sin(a), 0));
  }
  return b.rest(Pose::Upright);
}

ObjectShape soda_can(Builder& b) {
  const float h = b.s, r = h * b.u(0.26f, 0.28f), wall = 0.001f * h, neck = 0.84f * r, lid = 0.97f * h;
  const Path outer{{0, 0.07f * h}, {0.55f * r, 0.03f * h}, {0.8f * r, 0}, {r, 0.05f * h}, {r, 0.88f * h}, {neck, 0.96f * h}, {neck, h}};
  b.add(lathe_mesh(vessel_profile(outer, wall), 32));
  b.add(rod(neck - wall, lid, lid + 0.003f * h, 32));
  b.add(box_mesh({0.1f * r, -0.12f * r, lid + 0.003f * h}, {0.55f * r, 0.12f * r, lid + 0.006f * h}), Tone::Light);  // the tab
  return b.rest(b.chance(0.6) ? Pose::Side : Pose::Upright);
}

ObjectShape spoon(Builder& b) {
  const float l = b.s, bowl = l * b.u(0.3f, 0.38f), half_w = 0.5f * l * b.u(0.18f, 0.24f), depth = l * b.u(0.04f, 0.07f);
  const float t = 0.012f * l, hl = l - bowl;
  // The bowl: a shallow spherical cap, stretched along x into an oval.
  const float cap_r = (half_w * half_w + depth * depth) / (2 * depth), a1 = std::asin(half_w / cap_r);
  Path outer{{0, 0}};
  for (int k = 1; k <= 6; ++k) {
    const float a = a1 * static_cast<float>(k) / 6;
    outer.emplace_back(cap_r * std::sin(a), cap_r * (1 - std::cos(a)));
  }
  TriangleMesh m = lathe_mesh(vessel_profile(outer, t), 24);
  m.transform(scaling(V3(0.5f * bowl / half_w, 1, 1)));
  b.add(std::move(m), Tone::Body, shift(0.5f * l - 0.5f * bowl, 0, 0));
  // The handle rises from the floor to the bowl's rim.
  const float x_rim = 0.5f * l - bowl + 0.01f * l, lean = std::atan2(depth - t, hl);
  b.add(extrusion_mesh({{-hl, -0.045f * l}, {0, -0.025f * l}, {0, 0.025f * l}, {-hl, 0.045f * l}}, 0, t), Tone::Body,
        shift(x_rim, 0, depth - t) * turn(-lean, V3::UnitY()));
  return b.rest(Pose::Upright);
}

ObjectShape toaster(Builder& b) {
  const float l = b.s, w = b.s * b.u(0.55f, 0.65f), h = b.s * b.u(0.6f, 0.72f), wall = 0.0017f * b.s;
  b.add(extrusion_mesh(rounded_rect(l, w, 0.15f * w), 0, h));
  b.cavity(extrusion_mesh(rounded_rect(l - 2 * wall, w - 2 * wall, 0.15f * w - wall), wall, h - wall));
  const int slots = b.chance(0.7) ? 2 : 4;
  for (int k = 0; k < slots; ++k) {
    const float y = -0.3f * w + 0.6f * w * (static_cast<float>(k) + 0.5f) / static_cast<float>(slots);
    b.add(box_mesh({-0.36f * l, y - 0.04f * w, h}, {0.36f * l, y + 0.04f * w, h + 0.003f * b.s}), Tone::Dark);
  }
  b.add(box_mesh({0.5f * l, -0.05f * w, 0.75f * h}, {0.5f * l + 0.05f * b.s, 0.05f * w, 0.85f * h}), Tone::Accent);  // the lever
  b.add(rod(0.07f * h, 0, 0.02f * b.s, 16), Tone::Light, shift(0.5f * l, 0, 0.35f * h) * turn(0.5f * kPi, V3::UnitY()));  // the dial
  return b.rest(Pose::Upright);
}

ObjectShape toothbrush(Builder& b) {
  const float l = b.s, t = 0.04f * l, end = 0.07f * l, neck = 0.04f * l, head = 0.065f * l, head_len = 0.17f * l;
  const float xh = 0.5f * l - head_len;
  b.add(extrusion_mesh({{-0.5f * l, -0.5f * end}, {xh - 0.12f * l, -0.5f * neck}, {xh, -0.5f * head}, {0.5f * l, -0.5f * head},
                        {0.5f * l, 0.5f * head}, {xh, 0.5f * head}, {xh - 0.12f * l, 0.5f * neck}, {-0.5f * l, 0.5f * end}},
                       0, t));
  const int rows = 3, cols = 7 + b.pick(3);
  const float px = 0.95f * head_len / static_cast<float>(cols), py = 0.9f * head / static_cast<float>(rows), bristle = l * b.u(0.05f, 0.07f);
  const Tone tone = b.chance(0.6) ? Tone::Light : Tone::Accent;
  for (int i = 0; i < cols; ++i)
    for (int j = 0; j < rows; ++j) {
      const float x = xh + 0.025f * head_len + px * (static_cast<float>(i) + 0.5f), y = -0.45f * head + py * (static_cast<float>(j) + 0.5f);
      b.add(box_mesh({x - 0.32f * px, y - 0.32f * py, t}, {x + 0.32f * px, y + 0.32f * py, t + bristle}), tone);
    }
  return b.rest(b.chance(0.6) ? Pose::Upright : Pose::Side);
}

ObjectShape toy(Builder& b) {
  const float l = b.s;
  const int kind = b.pick(3);
  if (kind == 0) {  // a toy car: a body, a cabin and four wheels
    const float w = 0.45f * l, wheel = 0.12f * l, lift = 0.6f * wheel, bh = 0.22f * l;
    b.add(box_mesh({-0.5f * l, -0.5f * w, lift}, {0.5f * l, 0.5f * w, lift + bh}));
    b.add(box_mesh({-0.25f * l, -0.42f * w, lift + bh}, {0.2f * l, 0.42f * w, lift + bh + 0.16f * l}), Tone::Light);
    for (float x : {-0.32f * l, 0.32f * l})
      for (float side : {-1.0f, 1.0f})
        b.add(rod(wheel, 0, 0.08f * l, 16), Tone::Dark, shift(x, side * 0.5f * w, wheel) * turn(-side * 0.5f * kPi, V3::UnitX()));
  } else if (kind == 1) {  // a duck: an oval body, a head resting on it, a beak
    const float bw = 0.3f * l, bh = 0.25f * l;
    TriangleMesh body = lathe_mesh(arc({0, 0}, 1.0f, -0.5f * kPi, 0.5f * kPi, 10), 20);
    body.transform(shift(-0.1f * l, 0, bh) * scaling(V3(0.4f * l, bw, bh)));
    b.add(std::move(body));
    const float hr = 0.17f * l;
    b.add(lathe_mesh(arc({0, 0}, hr, -0.5f * kPi, 0.5f * kPi, 8), 16), Tone::Body, shift(0.15f * l, 0, 2 * bh + 0.6f * hr));
    b.add(lathe_mesh({{0, 0}, {0.06f * l, 0}, {0, 0.18f * l}}, 12), Tone::Accent,
          shift(0.15f * l + 0.9f * hr, 0, 2 * bh + 0.6f * hr) * turn(0.5f * kPi, V3::UnitY()));
  } else {  // stacked blocks, each turned a little
    const int n = 2 + b.pick(2);
    float z = 0;
    for (int k = 0; k < n; ++k) {
      const float side = l * b.u(0.3f, 0.45f);
      b.add(box_mesh({-side / 2, -side / 2, 0}, {side / 2, side / 2, side}), k % 2 ? Tone::Accent : Tone::Body,
            shift(b.u(-0.05f, 0.05f) * l, b.u(-0.05f, 0.05f) * l, z) * turn(b.u(-0.4f, 0.4f), V3::UnitZ()));
      z += side;
    }
  }
  return b.rest(Pose::Upright);
}

ObjectShape vase(Builder& b) {
  const float h = b.s, base = h * b.u(0.1f, 0.16f), belly = h * b.u(0.16f, 0.24f), neck = h * b.u(0.06f, 0.11f);
  const float zb = h * b.u(0.25f, 0.5f), zn = h * b.u(0.75f, 0.85f), lip = neck * b.u(1.1f, 1.7f);
  b.add(lathe_mesh(vessel_profile(eased({{0, 0}, {base, 0}, {belly, zb}, {neck, zn}, {lip, h}}, 4), 0.015f * h), 28));
  return b.rest(b.chance(0.6) ? Pose::Upright : Pose::Side);
}

ObjectShape watch(Builder& b) {
  const float l = b.s, rc = 0.35f * l, t = l * b.u(0.18f, 0.25f), face = 0.01f * l, strap = 0.5f * l - rc;
  if (b.chance(0.7)) b.add(rod(rc, 0, t, 28));
  else b.add(extrusion_mesh(rounded_rect(2 * rc, 2 * rc, 0.25f * rc), 0, t));
  b.add(rod(0.82f * rc, t, t + face, 28), Tone::Light);
  for (float side : {-1.0f, 1.0f}) {  // strap stubs, sunk a little into the case (a sliver of overlap)
    const float x0 = side * 0.9f * rc, x1 = side * (rc + strap);
    b.add(box_mesh({std::min(x0, x1), -0.55f * rc, 0.1f * t}, {std::max(x0, x1), 0.55f * rc, 0.5f * t}), Tone::Accent);
  }
  return b.rest(Pose::Upright);
}

ObjectShape wineglass(Builder& b) {
  const float h = b.s, foot = h * b.u(0.15f, 0.2f), stem = h * b.u(0.02f, 0.03f), zs = h * b.u(0.35f, 0.5f);
  const float bowl = h * b.u(0.17f, 0.22f), rim = bowl * b.u(0.75f, 0.92f), zm = zs + (h - zs) * b.u(0.35f, 0.5f), wall = 0.006f * h;
  b.add(lathe_mesh({{0, 0}, {foot, 0}, {foot, 0.015f * h}, {stem, 0.05f * h}, {stem, zs}, {0, zs}}, 24));
  Path outer{{0, zs}};
  const Path curve = eased({{stem, zs}, {bowl, zm}, {rim, h}}, 5);
  outer.insert(outer.end(), curve.begin(), curve.end());
  b.add(lathe_mesh(vessel_profile(outer, wall), 28));
  return b.rest(b.chance(0.5) ? Pose::Upright : Pose::Side);
}

using Form = std::function<ObjectShape(Builder&)>;
const std::vector<std::pair<std::string, Form>>& forms() {
  static const std::vector<std::pair<std::string, Form>> f = {
      {"bookend", bookend},       {"bottle", bottle},
      {"bottle_cork", bottle_cork}, {"bowl", bowl},
      {"box", box},               {"calculator", calculator},
      {"candle", candle},         {"clothesbrush", clothesbrush},
      {"coaster", coaster},       {"cup", cup},
      {"flashlight_battery", flashlight_battery}, {"fork", fork},
      {"golf_ball", golf_ball},   {"headphone", headphone},
      {"ipod", ipod},             {"jug", jug},
      {"key", key},               {"kitchen_utensil", kitchen_utensil},
      {"knife", knife},           {"pen", pen},
      {"pepper_mill", pepper_mill}, {"shirt_button", shirt_button},
      {"soda_can", soda_can},     {"spoon", spoon},
      {"toaster", toaster},       {"toothbrush", toothbrush},
      {"toy", toy},               {"vase", vase},
      {"watch", watch},           {"wineglass", wineglass}};
  return f;
}

}  // namespace

Eigen::Vector3d ObjectShape::extent() const {
  Eigen::AlignedBox3f b;
  for (const auto& p : parts) b.extend(p.mesh.bounds());
  if (b.isEmpty()) return Eigen::Vector3d::Zero();
  return b.sizes().cast<double>();
}

double ObjectShape::volume() const {
  double v = 0;
  for (const auto& p : parts) v += p.mesh.volume();
  return v;
}

const std::vector<std::string>& shape_forms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, form] : forms()) n.push_back(name);
    return n;
  }();
  return names;
}

bool is_shape_form(const std::string& form) {
  const auto& n = shape_forms();
  return std::find(n.begin(), n.end(), form) != n.end();
}

ObjectShape build_shape(const std::string& form, double size, std::uint64_t seed) {
  if (!(size > 0)) throw std::invalid_argument("object shape: size must be positive, got " + std::to_string(size));
  for (const auto& [name, build] : forms())
    if (name == form) {
      Builder b(static_cast<float>(size), seed);
      return build(b);
    }
  throw std::invalid_argument("object shape: unknown form '" + form + "'");
}

ObjectShape primitive_shape(Shape shape, const Eigen::Vector3d& extent) {
  const V3 h = (0.5 * extent).cast<float>();
  ObjectShape s;
  TriangleMesh m;
  switch (shape) {
    case Shape::Box: m = box_mesh({-h.x(), -h.y(), 0}, {h.x(), h.y(), 2 * h.z()}); break;
    case Shape::Sphere:
      m = lathe_mesh(arc({0, 0}, 1.0f, -0.5f * kPi, 0.5f * kPi, 10), 16);
      m.transform(shift(0, 0, h.z()) * scaling(h));
      break;
    case Shape::Cylinder: {
      const bool upright = std::abs(h.x() - h.y()) <= 1e-6f * h.x() && std::abs(h.y() - h.z()) > 1e-6f * h.x();
      m = rod(1.0f, -1.0f, 1.0f, 20);
      if (upright) m.transform(shift(0, 0, h.z()) * scaling(h));
      else m.transform(shift(0, 0, h.z()) * scaling(h) * turn(0.5f * kPi, V3::UnitY()));
      break;
    }
  }
  s.parts.push_back({std::move(m), Tone::Body});
  return s;
}

}  // namespace daf::sim
