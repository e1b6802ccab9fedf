// `dafctl launch FILE`: start and supervise a launch file's components
// (or, with --graph / --dot, draw its topic graph and start nothing).
#include <unistd.h>

#include <iostream>

#include "command_family.hpp"
#include "dds_flags.hpp"
#include "launch_file.hpp"
#include "supervisor.hpp"
#include "topic_graph.hpp"

namespace daf::dafctl {
namespace {

struct LaunchCommand final : CommandFamily {
  std::string file;
  bool no_shm_clean = false;
  std::string host;
  bool graph = false, dot = false;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* cmd = app.add_subcommand("launch", "Start and supervise the components of a launch file");
    cmd->add_option("file", file, "launch file (YAML, see config/launch/)")->required();
    cmd->add_flag("--graph", graph, "print which component writes and reads each topic, and start nothing");
    cmd->add_flag("--dot", dot, "the same graph in Graphviz DOT (dafctl launch FILE --dot | dot -Tsvg)");
    cmd->add_option("--host", host, "start only the components that name this host (a stack spread over hosts)");
    cmd->add_flag("--no-shm-clean", no_shm_clean, "do not run 'fastdds shm clean' after the stack stops");
    cmd->footer(
        "Each component runs as its own process with its parameters and remaps; its output is\n"
        "prefixed with its name. SIGINT/SIGTERM stop the stack. The exit code is non-zero when a\n"
        "required component fails for good. --domain/--prefix/--transport override the file.");
    cmd->callback([this, &action] {
      action = [this] {
        auto spec = launch::load_launch_file(file, {launch::executable_dir()});
        if (!host.empty()) launch::select_host(spec, host);
        dds_flags().override_spec(spec);
        if (graph || dot) {
          const auto topics = launch::topic_graph(spec);
          std::cout << (dot ? launch::graph_dot(topics, spec) : launch::graph_text(topics, spec));
          return 0;
        }
        launch::SupervisorOptions options;
        if (no_shm_clean) options.shm_clean_command.clear();
        options.color = isatty(STDOUT_FILENO);
        return launch::Supervisor(std::move(spec), options).run();
      };
    });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(LaunchCommand, 10)

}  // namespace daf::dafctl
