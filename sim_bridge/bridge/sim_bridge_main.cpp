// daf_sim_bridge: the embedded simulator's episodes over DDS.
#include "sim_bridge_node.hpp"

int main(int argc, char** argv) { return daf::runtime::run_component<daf::sim_bridge::SimBridge>(argc, argv); }
