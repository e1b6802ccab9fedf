// daf_inversion: the gradient-inversion baseline (Ceres through the DAF's
// generator) as a process, on topics of its own.
#include "sound_perception.hpp"

namespace {
struct Inversion : daf::perception::SoundPerception {
  Inversion(int argc, char** argv) : SoundPerception("inversion", "gradient_inversion", argc, argv) {}
};
}  // namespace

int main(int argc, char** argv) { return daf::runtime::run_component<Inversion>(argc, argv); }
