#include "daf/sim/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace daf::sim {
namespace {

double cross2(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (static_cast<double>(a.x()) - o.x()) * (static_cast<double>(b.y()) - o.y()) -
         (static_cast<double>(a.y()) - o.y()) * (static_cast<double>(b.x()) - o.x());
}

// p inside or on the triangle abc (counter-clockwise).
bool in_triangle(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

bool on_segment(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

// Segments ab and cd meet (cross, touch or overlap).
bool segments_meet(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, const Eigen::Vector2f& d) {
  const double d1 = cross2(c, d, a), d2 = cross2(c, d, b), d3 = cross2(a, b, c), d4 = cross2(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && on_segment(a, c, d)) || (d2 == 0 && on_segment(b, c, d)) || (d3 == 0 && on_segment(c, a, b)) ||
         (d4 == 0 && on_segment(d, a, b));
}

Eigen::Vector2f left_normal(const Eigen::Vector2f& from, const Eigen::Vector2f& to) {
  const Eigen::Vector2f d = (to - from).normalized();
  return {-d.y(), d.x()};
}

}  // namespace

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(), c = vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6;
}

double TriangleMesh::area() const {
  double s = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(), c = vertices[t[2]].cast<double>();
    s += 0.5 * (b - a).cross(c - a).norm();
  }
  return s;
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::append(const TriangleMesh& m, const Eigen::Affine3f& to) {
  const auto base = static_cast<unsigned>(vertices.size());
  for (const auto& v : m.vertices) vertices.push_back(to * v);
  const bool mirror = to.linear().determinant() < 0;
  for (const auto& t : m.triangles)
    triangles.push_back(mirror ? std::array<unsigned, 3>{base + t[0], base + t[2], base + t[1]}
                               : std::array<unsigned, 3>{base + t[0], base + t[1], base + t[2]});
}

void TriangleMesh::transform(const Eigen::Affine3f& to) {
  TriangleMesh moved;
  moved.append(*this, to);
  *this = std::move(moved);
}

bool TriangleMesh::is_closed() const {
  std::map<std::pair<unsigned, unsigned>, int> directed;
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != 1) return false;
  }
  return true;
}

TriangleMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const std::vector<Eigen::Vector2f> rect{{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
  return extrusion_mesh(rect, lo.z(), hi.z());
}

TriangleMesh lathe_mesh(const std::vector<Eigen::Vector2f>& profile, int segments) {
  if (profile.size() < 3) throw std::invalid_argument("lathe: a profile needs at least 3 points");
  if (segments < 3) throw std::invalid_argument("lathe: at least 3 segments, got " + std::to_string(segments));
  if (polygon_area(profile) <= 0) throw std::invalid_argument("lathe: the profile must be counter-clockwise in (r, z)");
  if (!is_simple_polygon(profile)) throw std::invalid_argument("lathe: the profile crosses itself");
  TriangleMesh m;
  const std::size_t n = profile.size();
  std::vector<unsigned> base(n);
  float scale = 0;
  for (const auto& p : profile) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const float axis = 1e-6f * scale;  // rounding of cos(pi / 2) is on the axis
  auto on_axis = [&](std::size_t i) { return profile[i].x() <= axis; };
  for (std::size_t i = 0; i < n; ++i) {
    if (profile[i].x() < -axis) throw std::invalid_argument("lathe: a profile point has r < 0");
    base[i] = static_cast<unsigned>(m.vertices.size());
    if (on_axis(i)) {
      m.vertices.emplace_back(0.0f, 0.0f, profile[i].y());
      continue;
    }
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * M_PI * k / segments;
      m.vertices.emplace_back(static_cast<float>(profile[i].x() * std::cos(phi)), static_cast<float>(profile[i].x() * std::sin(phi)),
                              profile[i].y());
    }
  }
  auto at = [&](std::size_t i, int k) { return on_axis(i) ? base[i] : base[i] + static_cast<unsigned>(k % segments); };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (on_axis(i) && on_axis(j)) continue;
    for (int k = 0; k < segments; ++k) {
      if (on_axis(i)) m.triangles.push_back({at(i, k), at(j, k + 1), at(j, k)});
      else if (on_axis(j)) m.triangles.push_back({at(i, k), at(i, k + 1), at(j, k)});
      else {
        m.triangles.push_back({at(i, k), at(i, k + 1), at(j, k + 1)});
        m.triangles.push_back({at(i, k), at(j, k + 1), at(j, k)});
      }
    }
  }
  return m;
}

bool is_simple_polygon(const std::vector<Eigen::Vector2f>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j + 1 == n) continue;  // the closing edge and the first share a corner
      if (segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return false;
    }
  return true;
}

double polygon_area(const std::vector<Eigen::Vector2f>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += static_cast<double>(u.x()) * v.y() - static_cast<double>(v.x()) * u.y();
  }
  return a / 2;
}

std::vector<std::array<unsigned, 3>> triangulate(const std::vector<Eigen::Vector2f>& polygon) {
  if (polygon.size() < 3) throw std::invalid_argument("triangulate: a polygon needs at least 3 points");
  if (polygon_area(polygon) <= 0) throw std::invalid_argument("triangulate: the polygon must be counter-clockwise");
  if (!is_simple_polygon(polygon)) throw std::invalid_argument("triangulate: the outline crosses itself");
  std::vector<unsigned> left(polygon.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = static_cast<unsigned>(i);
  std::vector<std::array<unsigned, 3>> out;
  // An ear: a convex corner with no other corner of the polygon inside it. A
  // corner on a straight edge (area 0) is clipped only when no true ear is
  // left, as a degenerate triangle that keeps the cap's edges shared.
  auto is_ear = [&](std::size_t k, bool allow_flat) {
    const std::size_t m = left.size();
    const auto& a = polygon[left[(k + m - 1) % m]];
    const auto& b = polygon[left[k]];
    const auto& c = polygon[left[(k + 1) % m]];
    const double turn = cross2(a, b, c);
    const double scale = (b - a).squaredNorm() + (c - b).squaredNorm();
    if (allow_flat ? turn < -1e-9 * scale : turn <= 1e-9 * scale) return false;
    for (std::size_t q = 0; q < m; ++q) {
      if (q == k || q == (k + 1) % m || q == (k + m - 1) % m) continue;
      const auto& p = polygon[left[q]];
      if (p == a || p == b || p == c) continue;
      if (in_triangle(p, a, b, c)) return false;
    }
    return true;
  };
  while (left.size() > 3) {
    const std::size_t m = left.size();
    std::size_t ear = m;
    for (std::size_t k = 0; k < m && ear == m; ++k)
      if (is_ear(k, false)) ear = k;
    for (std::size_t k = 0; k < m && ear == m; ++k)
      if (is_ear(k, true)) ear = k;
    if (ear == m) throw std::invalid_argument("triangulate: the outline crosses itself (no ear left)");
    out.push_back({left[(ear + m - 1) % m], left[ear], left[(ear + 1) % m]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

TriangleMesh extrusion_mesh(const std::vector<Eigen::Vector2f>& outline, float z0, float z1) {
  if (!(z1 > z0)) throw std::invalid_argument("extrusion: z1 must exceed z0");
  const auto caps = triangulate(outline);
  TriangleMesh m;
  const auto n = static_cast<unsigned>(outline.size());
  for (const auto& p : outline) m.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : outline) m.vertices.emplace_back(p.x(), p.y(), z1);
  for (const auto& t : caps) {
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top, facing +z
    m.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing -z
  }
  for (unsigned i = 0; i < n; ++i) {
    const unsigned j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

std::vector<Eigen::Vector2f> vessel_profile(const std::vector<Eigen::Vector2f>& outer, float wall) {
  if (outer.size() < 2 || outer.front().x() != 0) throw std::invalid_argument("vessel: the outer profile must start on the axis");
  if (!(wall > 0)) throw std::invalid_argument("vessel: the wall must be thicker than 0");
  const std::size_t n = outer.size();
  std::vector<Eigen::Vector2f> inner(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector2f normal;
    if (i == 0) normal = left_normal(outer[0], outer[1]);
    else if (i + 1 == n) normal = left_normal(outer[n - 2], outer[n - 1]);
    else {
      const Eigen::Vector2f a = left_normal(outer[i - 1], outer[i]), b = left_normal(outer[i], outer[i + 1]);
      const Eigen::Vector2f mid = (a + b).normalized();
      normal = mid / std::max(0.5f, mid.dot(a));  // a mitre, no longer than twice the wall
    }
    inner[i] = outer[i] + wall * normal;
    inner[i].x() = std::max(0.0f, inner[i].x());
  }
  inner[0].x() = 0;
  std::vector<Eigen::Vector2f> profile(outer);
  profile.insert(profile.end(), inner.rbegin(), inner.rend());
  return profile;
}

std::vector<Eigen::Vector2f> arc(const Eigen::Vector2f& c, float r, float a0, float a1, int n) {
  std::vector<Eigen::Vector2f> p;
  for (int k = 0; k <= n; ++k) {
    const float a = a0 + (a1 - a0) * static_cast<float>(k) / static_cast<float>(n);
    p.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return p;
}

}  // namespace daf::sim
