// daf_agent: the uncertainty-aware search agent.
#include "agent_node.hpp"

int main(int argc, char** argv) { return daf::runtime::run_component<daf::agent_node::AgentNode>(argc, argv); }
