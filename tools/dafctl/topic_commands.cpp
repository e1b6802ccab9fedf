// `dafctl topic list | echo | hz`: the topic tools (topic_tools.hpp) as commands.
#include <iostream>

#include "command_family.hpp"
#include "dds_flags.hpp"
#include "topic_tools.hpp"

namespace daf::dafctl {
namespace {

struct TopicCommands final : CommandFamily {
  double wait_s = 2.0;
  std::string echo_name;
  dafctl::EchoOptions echo;
  std::string hz_name;
  double window_s = 1.0, hz_timeout = 0;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* topic = app.add_subcommand("topic", "Look at live topics");
    topic->require_subcommand(1);

    auto* list = topic->add_subcommand("list", "List the topics seen on the domain: name, type, writers, readers");
    list->add_option("--wait", wait_s, "seconds of discovery before printing")->capture_default_str();
    list->callback([this, &action] { action = [this] { return dafctl::topic_list(dafctl_node_options(), wait_s, std::cout); }; });

    auto* e = topic->add_subcommand("echo", "Print the messages of a topic (YAML, or JSON lines with --json)");
    e->add_option("name", echo_name, "topic name, prefix included (as topic list shows it)")->required();
    e->add_flag("--json", echo.json, "one JSON object per line");
    e->add_flag("--full", echo.full, "print every array element instead of a summary");
    e->add_option("--count", echo.count, "exit after this many messages");
    e->add_option("--timeout", echo.timeout_s, "exit after this many seconds");
    e->callback([this, &action] { action = [this] { return dafctl::topic_echo(dafctl_node_options(), echo_name, echo, std::cout); }; });

    auto* hz = topic->add_subcommand("hz", "Print the message rate of a topic");
    hz->add_option("name", hz_name, "topic name, prefix included")->required();
    hz->add_option("--window", window_s, "seconds per report")->capture_default_str();
    hz->add_option("--timeout", hz_timeout, "exit after this many seconds");
    hz->callback([this, &action] { action = [this] { return dafctl::topic_hz(dafctl_node_options(), hz_name, window_s, hz_timeout, std::cout); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(TopicCommands, 20)

}  // namespace daf::dafctl
