// daf_sound_perception: the DAF's reading of each sound and its loss map.
#include "sound_perception.hpp"

namespace {
struct Daf : daf::perception::SoundPerception {
  Daf(int argc, char** argv) : SoundPerception("sound_perception", "daf", argc, argv) {}
};
}  // namespace

int main(int argc, char** argv) { return daf::runtime::run_component<Daf>(argc, argv); }
