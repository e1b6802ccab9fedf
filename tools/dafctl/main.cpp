// dafctl: the one command-line tool of the stack (see docs/dafctl.md).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <climits>
#include <iostream>
#include <set>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/node.hpp"
#include "dds_flags.hpp"
#include "launch_file.hpp"
#include "supervisor.hpp"
#include "audio_commands.hpp"
#include "conform_commands.hpp"
#include "bag_commands.hpp"
#include "security_commands.hpp"
#include "model_commands.hpp"
#include "vision_commands.hpp"
#include "nav_commands.hpp"
#include "sim_commands.hpp"
#include "topic_tools.hpp"

namespace {

using namespace daf;

// The flags of this run, exported before any command runs (dds_flags.hpp).
struct Globals {
  dafctl::DdsFlags& flags = dafctl::dds_flags();
  runtime::NodeOptions node_options() const { return runtime::NodeOptions::from_environment("dafctl"); }
};

void add_launch(CLI::App& app, Globals& g, std::function<int()>& action) {
  auto* cmd = app.add_subcommand("launch", "Start and supervise the components of a launch file");
  static std::string file;
  static bool no_shm_clean = false;
  static std::string host;
  cmd->add_option("file", file, "launch file (YAML, see config/launch/)")->required();
  cmd->add_option("--host", host, "start only the components that name this host (a stack spread over hosts)");
  cmd->add_flag("--no-shm-clean", no_shm_clean, "do not run 'fastdds shm clean' after the stack stops");
  cmd->footer(
      "Each component runs as its own process with its parameters and remaps; its output is\n"
      "prefixed with its name. SIGINT/SIGTERM stop the stack. The exit code is non-zero when a\n"
      "required component fails for good. --domain/--prefix/--transport override the file.");
  cmd->callback([&g, &action] {
    action = [&g] {
      auto spec = launch::load_launch_file(file, {launch::executable_dir()});
      if (!host.empty()) launch::select_host(spec, host);
      g.flags.override_spec(spec);
      launch::SupervisorOptions options;
      if (no_shm_clean) options.shm_clean_command.clear();
      options.color = isatty(STDOUT_FILENO);
      return launch::Supervisor(std::move(spec), options).run();
    };
  });
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s + ",") {
    if (c != ',') {
      cur += c;
    } else if (!cur.empty()) {
      out.push_back(cur);
      cur.clear();
    }
  }
  return out;
}

void add_bag(CLI::App& app, Globals& g, std::function<int()>& action) {
  static dafctl::RecordOptions r;
  static std::string record_topics;
  auto* rec = app.add_subcommand("record", "Record topics to an SQLite file laid out like rosbag2's (topics, messages: CDR)");
  rec->add_option("--out", r.out, "the recording (.db3; must not exist)")->required();
  rec->add_option("--topics", record_topics, "comma-separated full topic names (as topic list shows them)")->required();
  rec->add_option("--duration", r.duration_s, "seconds to record (default: until SIGINT/SIGTERM)");
  rec->add_option("--wait", r.wait_s, "seconds to wait for each topic's first writer")->capture_default_str();
  rec->callback([&] {
    action = [&] {
      r.topics = split_commas(record_topics);
      return dafctl::record(g.node_options(), r, std::cout);
    };
  });
  static dafctl::PlayOptions p;
  static std::string play_topics;
  auto* play = app.add_subcommand("play", "Publish a recording again with its original timing");
  play->add_option("file", p.file, "a recording of dafctl record")->required();
  play->add_option("--rate", p.rate, "speed factor (2: twice as fast)")->capture_default_str();
  play->add_option("--topics", play_topics, "comma-separated topics to play (default: all)");
  play->add_option("--wait", p.wait_s, "seconds to wait for readers of every topic first")->capture_default_str();
  play->add_option("--lockstep", p.lockstep,
                   "an AgentAction topic of the recording: instead of playing it, wait for the agent under test to answer each "
                   "recorded step before playing on (a closed-loop replay, paced by the agent)");
  play->add_option("--lockstep-timeout", p.lockstep_timeout_s, "seconds to wait for each step's action")->capture_default_str();
  play->callback([&] {
    action = [&] {
      p.topics = split_commas(play_topics);
      return dafctl::play(g.node_options(), p, std::cout);
    };
  });
}

void add_topic(CLI::App& app, Globals& g, std::function<int()>& action) {
  auto* topic = app.add_subcommand("topic", "Look at live topics");
  topic->require_subcommand(1);

  static double wait_s = 2.0;
  auto* list = topic->add_subcommand("list", "List the topics seen on the domain: name, type, writers, readers");
  list->add_option("--wait", wait_s, "seconds of discovery before printing")->capture_default_str();
  list->callback([&] { action = [&] { return dafctl::topic_list(g.node_options(), wait_s, std::cout); }; });

  static std::string echo_name;
  static dafctl::EchoOptions echo;
  auto* e = topic->add_subcommand("echo", "Print the messages of a topic (YAML, or JSON lines with --json)");
  e->add_option("name", echo_name, "topic name, prefix included (as topic list shows it)")->required();
  e->add_flag("--json", echo.json, "one JSON object per line");
  e->add_flag("--full", echo.full, "print every array element instead of a summary");
  e->add_option("--count", echo.count, "exit after this many messages");
  e->add_option("--timeout", echo.timeout_s, "exit after this many seconds");
  e->callback([&] { action = [&] { return dafctl::topic_echo(g.node_options(), echo_name, echo, std::cout); }; });

  static std::string hz_name;
  static double window_s = 1.0, hz_timeout = 0;
  auto* hz = topic->add_subcommand("hz", "Print the message rate of a topic");
  hz->add_option("name", hz_name, "topic name, prefix included")->required();
  hz->add_option("--window", window_s, "seconds per report")->capture_default_str();
  hz->add_option("--timeout", hz_timeout, "exit after this many seconds");
  hz->callback([&] { action = [&] { return dafctl::topic_hz(g.node_options(), hz_name, window_s, hz_timeout, std::cout); }; });
}

// The commands that join a DDS domain, themselves or through the processes they start.
const std::set<std::string> kDdsCommands{"launch", "topic list", "topic echo", "topic hz", "record", "play", "sim serve", "sim conform", "eval-nav"};

std::string command_path(const CLI::App& app) {
  std::string path;
  for (const CLI::App* at = &app; !at->get_subcommands().empty();) {
    at = at->get_subcommands().front();
    path += (path.empty() ? "" : " ") + at->get_name();
  }
  return path;
}

// A DDS flag on a command without DDS is an error, not silently dropped;
// every value is checked (flags and environment) before anything starts.
void check_dds_flags(const CLI::App& app, const dafctl::DdsFlags& flags) {
  const std::string command = command_path(app);
  if (!kDdsCommands.count(command)) {
    if (flags.any()) throw runtime::ConfigError(flags.given() + ": 'dafctl " + command + "' does not use DDS");
    return;
  }
  flags.apply();
  (void)runtime::NodeOptions::from_environment("dafctl");  // a bad $DAF_* is named now
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dafctl: run and inspect the DAF stack (Disentangled Acoustic Fields, ROS-free, on Fast DDS)"};
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the subcommand
  app.footer(
      "--domain, --prefix, --transport and --security go before or after the subcommand and reach\n"
      "every process dafctl starts: the flag wins, then a launch file's value, then the environment\n"
      "(DAF_DOMAIN_ID, DAF_TOPIC_PREFIX, DAF_TRANSPORT, DAF_SECURITY_DIR), then the default. They are\n"
      "refused by commands that do not use DDS. Environment also: DAF_QOS_FILE (QoS profile XML,\n"
      "default config/qos/daf_qos.xml), DAF_SECURITY_IDENTITY (default: the component's name;\n"
      "dafctl's own is 'dafctl'). Examples:\n"
      "  dafctl launch config/launch/demo.yaml\n"
      "  dafctl --domain 42 topic list\n"
      "  dafctl topic echo demo/relayed/poses --json --count 3\n"
      "  dafctl topic hz demo/relayed/frames\n"
      "  dafctl sim rir --room 6,5,3 --materials ParquetOnConcrete,PlasterSmooth,AcousticCeilingTiles \\\n"
      "      --source 1,1,1.2 --listener 4,3,1.6,90 --binaural --out rir.wav\n"
      "See docs/dafctl.md.");
  Globals g;
  app.add_option("--domain", g.flags.domain, "DDS domain id 0..232 (flag, else $DAF_DOMAIN_ID, else 0)");
  app.add_option("--prefix", g.flags.prefix, "topic prefix: letters, digits, _ and / (flag, else $DAF_TOPIC_PREFIX)");
  app.add_option("--transport", g.flags.transport, "loopback | udp | lan | lan_udp (flag, else $DAF_TRANSPORT, else loopback)");
  app.add_option("--security", g.flags.security,
                 "DDS-Security files made by 'dafctl security init DIR' (flag, else $DAF_SECURITY_DIR; none: off)");
  std::function<int()> action;
  add_launch(app, g, action);
  add_topic(app, g, action);
  add_bag(app, g, action);
  dafctl::add_security_commands(app, action);
  dafctl::add_sim_commands(app, action);
  dafctl::add_conform_command(*app.get_subcommand("sim"), action);
  dafctl::add_audio_commands(app, action);
  dafctl::add_model_commands(app, action);
  dafctl::add_vision_commands(app, action);
  dafctl::add_nav_commands(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    check_dds_flags(app, g.flags);
    return action ? action() : 0;
  } catch (const runtime::ConfigError& e) {
    std::cerr << "dafctl: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dafctl: " << e.what() << "\n";
    return 1;
  }
}
