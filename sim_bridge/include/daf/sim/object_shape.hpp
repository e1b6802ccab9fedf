#pragma once
// The shape of a fallen object: a solid of a few parts, built procedurally
// for its category (a cup's wall and handle, a bottle's neck, a wineglass's
// stem and bowl, a fork's tines, a key's bow, a headphone's band...), with
// proportions, optional parts and the pose it came to rest in drawn per
// instance, so that no two cups are alike and a model cannot learn one
// instance. Hollow things are hollow: a cup's wall is a few millimetres
// thick, so the object's mass is its material's density times the volume of
// its parts (closed meshes whose volumes add: parts touch, they do not
// overlap, except where noted at the part).
//
// Proportions are our estimates of everyday objects (manufacturers' ranges
// where we know them: a standard soda can is 66 mm by 122 mm, a golf ball
// at least 42.67 mm, an AA cell 14.5 mm by 50.5 mm).
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "daf/sim/appearance.hpp"
#include "daf/sim/triangle_mesh.hpp"

namespace daf::sim {

// The primitives of simple props and tests.
enum class Shape { Box, Cylinder, Sphere };

struct ShapePart {
  TriangleMesh mesh;
  Tone tone = Tone::Body;
};

// An object in its resting pose: centred on the origin in x and y, standing
// on z = 0, with its footprint's longer side along x.
struct ObjectShape {
  std::vector<ShapePart> parts;

  Eigen::Vector3d extent() const;  // bounding box: length (x), depth (y), height (z), m
  double volume() const;           // of the solid, m^3
};

// The builders by name (objects.yaml's `shape`), one per category.
const std::vector<std::string>& shape_forms();
bool is_shape_form(const std::string& form);

// The shape of one instance: `size` is its largest dimension (m), `seed`
// draws its proportions, parts and resting pose. The same arguments give
// the same shape on every machine. Throws std::invalid_argument for an
// unknown form or a size <= 0.
ObjectShape build_shape(const std::string& form, double size, std::uint64_t seed);

// The primitive filling a bounding box (a cylinder's axis along x unless
// its section is the x-y footprint).
ObjectShape primitive_shape(Shape shape, const Eigen::Vector3d& extent);

}  // namespace daf::sim
