#pragma once
// Closed triangle meshes and the solids they are built from: boxes, lathes
// (a profile revolved about z: cups, bottles, wheels) and extrusions (an
// outline swept along z: forks, keys, handles). Each builder returns a
// closed mesh with outward normals (counter-clockwise seen from outside), so
// its volume follows from the divergence theorem and Embree sees every side.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace daf::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<unsigned, 3>> triangles;

  // Signed volume, sum of v0 . (v1 x v2) / 6: the enclosed volume of a closed
  // mesh with outward normals, in double precision.
  double volume() const;
  // Surface area (for tests and wall-thickness checks).
  double area() const;
  Eigen::AlignedBox3f bounds() const;
  // Appends `m` moved by `to`; a mirroring transform flips the winding so
  // normals stay outward.
  void append(const TriangleMesh& m, const Eigen::Affine3f& to = Eigen::Affine3f::Identity());
  void transform(const Eigen::Affine3f& to);
  // Every edge used exactly twice, once in each direction: closed and
  // consistently oriented (degenerate triangles on a lathe's axis aside).
  bool is_closed() const;
};

// The box [lo, hi].
TriangleMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);

// A closed profile in the (r, z) half-plane, r >= 0, counter-clockwise
// (the solid on the left going round), revolved about the z axis in
// `segments` steps. Vertices on the axis are shared, so a solid reaches the
// axis without a hole. Its volume is that of the revolved polygon with each
// circle replaced by a regular `segments`-gon: Pappus' 2 pi A r_c times
// segments sin(2 pi / segments) / (2 pi).
TriangleMesh lathe_mesh(const std::vector<Eigen::Vector2f>& profile, int segments = 24);

// A simple polygon in the (x, y) plane, counter-clockwise, from z0 to z1
// (z1 > z0). Caps are ear-clipped, so concave outlines (a fork's tines, a
// key's teeth) are fine; the outline must not cross itself.
TriangleMesh extrusion_mesh(const std::vector<Eigen::Vector2f>& outline, float z0, float z1);

// Triangles (indices into `polygon`) covering a simple counter-clockwise
// polygon, by ear clipping. Throws std::invalid_argument when it is not one.
std::vector<std::array<unsigned, 3>> triangulate(const std::vector<Eigen::Vector2f>& polygon);
// No two edges meet except neighbours at their shared corner.
bool is_simple_polygon(const std::vector<Eigen::Vector2f>& polygon);
// Shoelace area, positive for counter-clockwise.
double polygon_area(const std::vector<Eigen::Vector2f>& polygon);

// A closed (r, z) profile for a thin-walled vessel: `outer` runs from the
// axis at the bottom, (0, z_bottom), out and up to the rim; the inner
// surface is `outer` offset inwards by `wall`, so the profile closes through
// the rim and down the inside back to the axis.
std::vector<Eigen::Vector2f> vessel_profile(const std::vector<Eigen::Vector2f>& outer, float wall);

// Points on an arc of radius r about c from angle a0 to a1 (radians), n + 1
// of them, ends included.
std::vector<Eigen::Vector2f> arc(const Eigen::Vector2f& c, float r, float a0, float a1, int n);

}  // namespace daf::sim
