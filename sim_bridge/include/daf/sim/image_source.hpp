#pragma once
// The image-source method for a shoebox (Allen and Berkley 1979): every
// mirror image of the source on the lattice of room reflections, up to a
// reflection order, with its octave-band reflection amplitude.
#include <Eigen/Core>

#include <vector>

#include "daf/sim/shoebox_room.hpp"

namespace daf::sim {

struct ImageSource {
  Eigen::Vector3d position;
  int order = 0;          // reflections on the way (0 = the direct path)
  BandValues amplitude{};  // product of sqrt(1 - alpha) over the surfaces hit
};

// All images with at most `max_order` reflections, the direct source first.
std::vector<ImageSource> image_sources(const ShoeboxRoom& room, const Eigen::Vector3d& source, int max_order);

// Distance up to which the images of order <= max_order are complete: an
// image at distance d along a direction u has order of about
// d * (|ux|/L + |uy|/W + |uz|/H) <= d * |(1/L, 1/W, 1/H)|.
double complete_image_distance(const ShoeboxRoom& room, int max_order);

}  // namespace daf::sim
