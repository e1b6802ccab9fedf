// daf_vision_mapper: RGB-D frames to occupancy, semantic maps and object candidates.
#include "vision_mapper.hpp"

int main(int argc, char** argv) { return daf::runtime::run_component<daf::vision_mapper::VisionMapper>(argc, argv); }
