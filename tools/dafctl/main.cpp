// dafctl: the one command-line tool of the stack (see docs/dafctl.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <set>

#include "command_family.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/node.hpp"
#include "dds_flags.hpp"

namespace {

using namespace daf;

// The commands that join a DDS domain, themselves or through the processes they start.
const std::set<std::string> kDdsCommands{"launch", "topic list", "topic echo", "topic hz", "record", "play", "sim serve", "sim conform", "eval-nav", "foxglove"};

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
void check_dds_flags(const CLI::App& app, dafctl::DdsFlags& flags) {
  const std::string command = command_path(app);
  if (!kDdsCommands.count(command)) {
    if (flags.any()) throw config::ConfigError(flags.given() + ": 'dafctl " + command + "' does not use DDS");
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
  auto& flags = dafctl::dds_flags();  // exported before any command runs
  app.add_option("--domain", flags.domain, "DDS domain id 0..232, or free: one no other process on this host holds (flag, else $DAF_DOMAIN_ID, else 0)");
  app.add_option("--prefix", flags.prefix, "topic prefix: letters, digits, _ and / (flag, else $DAF_TOPIC_PREFIX)");
  app.add_option("--transport", flags.transport, "loopback | udp | lan | lan_udp (flag, else $DAF_TRANSPORT, else loopback)");
  app.add_option("--security", flags.security,
                 "DDS-Security files made by 'dafctl security init DIR' (flag, else $DAF_SECURITY_DIR; none: off)");
  std::function<int()> action;
  // Every family of commands registered itself (command_family.hpp); they
  // live as long as the app whose options bind their members.
  const auto families = dafctl::make_command_families();
  for (const auto& family : families) family->add(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    check_dds_flags(app, flags);
    return action ? action() : 0;
  } catch (const config::ConfigError& e) {
    std::cerr << "dafctl: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dafctl: " << e.what() << "\n";
    return 1;
  }
}
