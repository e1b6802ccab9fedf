// Launch-file parsing: a full valid file, and one clear error per bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>

#include "daf/config/config_error.hpp"
#include "launch_file.hpp"
#include "topic_graph.hpp"

namespace daf::launch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::path(::testing::TempDir()) / "daf_launch_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = fs::canonical(pattern);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_file(const fs::path& p, const std::string& text, bool executable = false) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  if (executable) fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

// Sets or unsets an environment variable for one test, restoring it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_.c_str(), old_->c_str(), 1);
    else
      unsetenv(name_.c_str());
  }

 private:
  std::string name_;
  std::optional<std::string> old_;
};

class LaunchFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_file(dir_.path() / "launch/bin/tool.sh", "#!/bin/sh\n", true);
    write_file(dir_.path() / "search/mytool", "#!/bin/sh\n", true);
    write_file(dir_.path() / "cfg/source.yaml", "rate: 10\n");
  }

  // Writes the launch file and returns its path.
  std::string launch(const std::string& yaml) {
    write_file(file_, yaml);
    return file_.string();
  }

  LaunchSpec load(const std::string& yaml) { return load_launch_file(launch(yaml), {search_dir()}); }

  // The ConfigError message loading `yaml` gives.
  std::string error(const std::string& yaml) {
    try {
      load(yaml);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "<no error>";
  }

  std::string search_dir() const { return (dir_.path() / "search").string(); }
  std::string f() const { return file_.string(); }

  ScopedEnv no_domain_env_{"DAF_DOMAIN_ID", nullptr};
  TempDir dir_;
  fs::path file_ = dir_.path() / "launch/demo.yaml";
};

constexpr const char* kFull = R"(
domain_id: 17
topic_prefix: "demo/"
transport: lan
stop_timeout: 2.5
frame_bytes: 1048576
components:
  - name: source
    executable: bin/tool.sh
    config: ../cfg/source.yaml
    params: {count: 1000, qos: {depth: 4, reliable: true}, ids: [1, 2, 3], label: "007", text: "x: y", empty: {}}
    remap: {frames: /camera/rgbd, poses: /slam/poses}
    args: ["--verbose", "x"]
    env: {FOO: bar, N: 3}
    restart: on-failure
    max_restarts: 5
    backoff: 0.25
    required: false
    shutdown_on_exit: true
    host: robot1
  - name: shell_1
    executable: sh
  - name: from-search
    executable: mytool
)";

TEST_F(LaunchFileTest, ParsesFullFile) {
  const LaunchSpec spec = load(kFull);
  EXPECT_EQ(spec.file, f());
  EXPECT_EQ(spec.domain_id, 17);
  EXPECT_EQ(spec.topic_prefix, "demo/");
  EXPECT_EQ(spec.transport, "lan");
  EXPECT_DOUBLE_EQ(spec.stop_timeout_s, 2.5);
  EXPECT_EQ(spec.frame_bytes, 1048576u);
  ASSERT_EQ(spec.components.size(), 3u);

  const ComponentSpec& s = spec.components[0];
  EXPECT_EQ(s.name, "source");
  EXPECT_EQ(s.executable, (dir_.path() / "launch/bin/tool.sh").string());
  EXPECT_EQ(s.config_file, (dir_.path() / "cfg/source.yaml").string());
  const KeyValues params{{"count", "1000"},   {"qos.depth", "4"},      {"qos.reliable", "true"},
                         {"ids", "[1, 2, 3]"}, {"label", "\"007\""},   {"text", "\"x: y\""},
                         {"empty", "{}"}};
  EXPECT_EQ(s.params, params);
  EXPECT_EQ(s.remap, (KeyValues{{"frames", "/camera/rgbd"}, {"poses", "/slam/poses"}}));
  EXPECT_EQ(s.env, (KeyValues{{"FOO", "bar"}, {"N", "3"}}));
  EXPECT_EQ(s.args, (std::vector<std::string>{"--verbose", "x"}));
  EXPECT_EQ(s.restart, RestartPolicy::OnFailure);
  EXPECT_EQ(s.max_restarts, 5);
  EXPECT_DOUBLE_EQ(s.backoff_s, 0.25);
  EXPECT_FALSE(s.required);
  EXPECT_TRUE(s.shutdown_on_exit);
  EXPECT_EQ(s.host, "robot1");
}

TEST_F(LaunchFileTest, AppliesDefaultsAndLooksUpBareNames) {
  const LaunchSpec spec = load(kFull);
  const ComponentSpec& sh = spec.components[1];
  EXPECT_TRUE(fs::path(sh.executable).is_absolute());
  EXPECT_EQ(fs::path(sh.executable).filename(), "sh");
  EXPECT_EQ(access(sh.executable.c_str(), X_OK), 0);
  EXPECT_TRUE(sh.config_file.empty());
  EXPECT_TRUE(sh.params.empty() && sh.remap.empty() && sh.env.empty() && sh.args.empty());
  EXPECT_EQ(sh.restart, RestartPolicy::Never);
  EXPECT_EQ(sh.max_restarts, 3);
  EXPECT_DOUBLE_EQ(sh.backoff_s, 0.5);
  EXPECT_TRUE(sh.required);
  EXPECT_FALSE(sh.shutdown_on_exit);
  EXPECT_EQ(spec.components[2].executable, search_dir() + "/mytool");
}

TEST_F(LaunchFileTest, SearchDirsComeBeforePath) {
  write_file(dir_.path() / "search/sh", "#!/bin/sh\n", true);
  const LaunchSpec spec = load("components: [{name: a, executable: sh}]");
  EXPECT_EQ(spec.components[0].executable, search_dir() + "/sh");
}

TEST_F(LaunchFileTest, MinimalFileDefaults) {
  const LaunchSpec spec = load("components: [{name: a, executable: sh}]");
  EXPECT_EQ(spec.domain_id, 0);
  EXPECT_EQ(spec.topic_prefix, "");
  EXPECT_EQ(spec.transport, "loopback");
  EXPECT_DOUBLE_EQ(spec.stop_timeout_s, 5.0);
  EXPECT_EQ(spec.frame_bytes, 0u);
}

TEST_F(LaunchFileTest, DomainIdFromEnvironment) {
  ScopedEnv env("DAF_DOMAIN_ID", "42");
  EXPECT_EQ(load("components: [{name: a, executable: sh}]").domain_id, 42);
  EXPECT_EQ(load("domain_id: 3\ncomponents: [{name: a, executable: sh}]").domain_id, 3);  // the file wins
}

TEST_F(LaunchFileTest, TopicPrefixFromEnvironment) {
  ScopedEnv env("DAF_TOPIC_PREFIX", "run7/");
  EXPECT_EQ(load("components: [{name: a, executable: sh}]").topic_prefix, "run7/");
  EXPECT_EQ(load("topic_prefix: ff/\ncomponents: [{name: a, executable: sh}]").topic_prefix, "ff/");  // the file wins
}

TEST_F(LaunchFileTest, TopicPrefixThatNoDdsVendorTakes) {
  EXPECT_EQ(error("topic_prefix: \"a b/\"\ncomponents: [{name: a, executable: sh}]"),
            f() + ": topic_prefix: 'a b/' holds ' ': DDS topic names take only letters, digits, '_' and '/'");
}

TEST_F(LaunchFileTest, DomainIdOutOfRangeFromEnvironment) {
  ScopedEnv env("DAF_DOMAIN_ID", "300");
  EXPECT_EQ(error("components: [{name: a, executable: sh}]"),
            f() + ": domain_id (from DAF_DOMAIN_ID): expected an integer 0..232, got '300'");
  ScopedEnv junk("DAF_DOMAIN_ID", "7x");
  EXPECT_THAT(error("components: [{name: a, executable: sh}]"), HasSubstr("DAF_DOMAIN_ID): expected an integer"));
}

TEST_F(LaunchFileTest, DomainIdOutOfRangeInFile) {
  EXPECT_EQ(error("domain_id: 233\ncomponents: [{name: a, executable: sh}]"),
            f() + ": domain_id: expected an integer 0..232, got '233'");
  EXPECT_EQ(error("domain_id: -1\ncomponents: [{name: a, executable: sh}]"),
            f() + ": domain_id: expected an integer 0..232, got '-1'");
  EXPECT_THAT(error("domain_id: many\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": domain_id: expected an integer, got 'many'"));
}

TEST_F(LaunchFileTest, BadRestartPolicy) {
  EXPECT_EQ(error("components:\n  - {name: a, executable: sh}\n  - {name: b, executable: sh, restart: sometimes}\n"),
            f() + ": components[1].restart: expected one of never, on-failure, got 'sometimes'");
}

TEST_F(LaunchFileTest, UnknownKeys) {
  EXPECT_THAT(error("domian_id: 3\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": domian_id: unknown key"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, restrat: never}]"),
              HasSubstr(f() + ": components[0].restrat: unknown key"));
}

TEST_F(LaunchFileTest, DuplicateNames) {
  EXPECT_EQ(error("components:\n  - {name: a, executable: sh}\n  - {name: b, executable: sh}\n"
                  "  - {name: a, executable: sh}\n"),
            f() + ": components[2].name: duplicate name 'a' (also components[0])");
}

TEST_F(LaunchFileTest, EmptyOrMissingComponents) {
  EXPECT_EQ(error("components: []"), f() + ": components: expected at least one component");
  EXPECT_EQ(error("domain_id: 1"), f() + ": components: missing required key");
  EXPECT_EQ(error("components: {a: 1}"), f() + ": components: expected a list of components");
}

TEST_F(LaunchFileTest, UnresolvableExecutable) {
  EXPECT_EQ(error("components:\n  - {name: a, executable: sh}\n  - {name: b, executable: sh}\n"
                  "  - {name: c, executable: daf_foo}\n"),
            f() + ": components[2].executable: 'daf_foo' not found in " + search_dir() + " or PATH");
  EXPECT_EQ(error("components: [{name: a, executable: bin/nope}]"),
            f() + ": components[0].executable: '" + (dir_.path() / "launch/bin/nope").string() + "' does not exist");
  write_file(dir_.path() / "launch/bin/plain", "not executable\n");
  EXPECT_THAT(error("components: [{name: a, executable: ./bin/plain}]"),
              HasSubstr(f() + ": components[0].executable: '" + (dir_.path() / "launch/bin/plain").string() +
                        "' is not an executable file"));
}

TEST_F(LaunchFileTest, NotFoundMessageWithoutSearchDirs) {
  try {
    load_launch_file(launch("components: [{name: a, executable: daf_foo}]"), {});
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), f() + ": components[0].executable: 'daf_foo' not found in PATH");
  }
}

TEST_F(LaunchFileTest, MissingConfigFile) {
  EXPECT_EQ(error("components: [{name: a, executable: sh, config: ../cfg/missing.yaml}]"),
            f() + ": components[0].config: file '" + (dir_.path() / "cfg/missing.yaml").string() +
                "' does not exist");
}

TEST_F(LaunchFileTest, OtherBadValues) {
  EXPECT_THAT(error("components: [{name: 'bad name', executable: sh}]"),
              HasSubstr(f() + ": components[0].name: 'bad name' must match [A-Za-z0-9_-]+"));
  EXPECT_THAT(error("components: [{executable: sh}]"), HasSubstr(f() + ": components[0].name: missing required key"));
  EXPECT_THAT(error("components: [{name: a}]"), HasSubstr(f() + ": components[0].executable: missing required key"));
  EXPECT_THAT(error("transport: tcp\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": transport: expected one of loopback, udp, lan, lan_udp, got 'tcp'"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, max_restarts: lots}]"),
              HasSubstr(f() + ": components[0].max_restarts: expected an integer, got 'lots'"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, backoff: -1}]"),
              HasSubstr(f() + ": components[0].backoff: expected a non-negative number"));
  EXPECT_THAT(error("stop_timeout: -2\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": stop_timeout: expected a non-negative number"));
  EXPECT_THAT(error("frame_bytes: 1000\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": frame_bytes: 1000 is neither 0 (no data-sharing) nor in 4096..67108864 bytes"));
  EXPECT_THAT(error("frame_bytes: lots\ncomponents: [{name: a, executable: sh}]"),
              HasSubstr(f() + ": frame_bytes: expected an integer, got 'lots'"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, params: [1, 2]}]"),
              HasSubstr(f() + ": components[0].params: expected a map"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, remap: {frames: {x: 1}}}]"),
              HasSubstr(f() + ": components[0].remap.frames: expected a string"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, env: {'1BAD': x}}]"),
              HasSubstr(f() + ": components[0].env.1BAD: not a valid environment variable name"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, required: maybe}]"),
              HasSubstr(f() + ": components[0].required: expected a boolean"));
  EXPECT_THAT(error("components: [a, b]"), HasSubstr(f() + ": components[0]: expected a map"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, params: {qos: {? [1] : x}}}]"),
              HasSubstr(f() + ": components[0].params.qos.?: keys must be plain scalars"));
}

TEST_F(LaunchFileTest, ErrorsAreOneLine) {
  for (const char* yaml : {"components: []", "components: [{name: a, executable: daf_foo}]",
                           "components: [{name: a, executable: sh, restart: x}]", "components: [{name: [1"}) {
    const std::string message = error(yaml);
    EXPECT_THAT(message, HasSubstr(f())) << yaml;
    EXPECT_THAT(message, Not(HasSubstr("\n"))) << yaml;
  }
}

TEST_F(LaunchFileTest, CommandLineFromFile) {
  const ComponentSpec s = load(kFull).components[0];
  const std::vector<std::string> expected{
      s.executable, "--name", "source", "--config", s.config_file, "--set", "count=1000", "--set", "qos.depth=4",
      "--set", "qos.reliable=true", "--set", "ids=[1, 2, 3]", "--set", "label=\"007\"", "--set", "text=\"x: y\"",
      "--set", "empty={}", "--remap", "frames=/camera/rgbd", "--remap", "poses=/slam/poses", "--verbose", "x"};
  EXPECT_EQ(command_line(s), expected);
}

// Declared roles reach the process (which checks them) and draw the graph;
// a remap of a role the component does not declare is caught at load.
TEST_F(LaunchFileTest, DeclaredRolesGoToTheProcessAndDrawTheGraph) {
  const auto spec = load(R"(
topic_prefix: p/
components:
  - {name: cam, executable: sh, outputs: [frames], remap: {frames: raw}}
  - {name: relay, executable: sh, inputs: [in], outputs: [out], remap: {in: raw, out: /abs/cooked}}
  - {name: viewer, executable: sh, inputs: [in, extra], remap: {in: /abs/cooked}}
  - {name: quiet, executable: sh, inputs: [], outputs: []}
  - {name: legacy, executable: sh}
)");
  const auto argv = command_line(spec.components[1]);
  const std::vector<std::string> tail(argv.end() - 4, argv.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"--inputs", "in", "--outputs", "out"}));
  const auto quiet = command_line(spec.components[3]);
  EXPECT_EQ(std::vector<std::string>(quiet.end() - 4, quiet.end()),
            (std::vector<std::string>{"--inputs", "", "--outputs", ""}));
  EXPECT_FALSE(spec.components[4].inputs.has_value());

  const auto g = topic_graph(spec);
  ASSERT_EQ(g.topics.size(), 3u);  // p/raw, abs/cooked (absolute: no prefix), p/extra
  EXPECT_EQ(g.topics.at("p/raw").writers, (std::set<std::string>{"cam"}));
  EXPECT_EQ(g.topics.at("p/raw").readers, (std::set<std::string>{"relay"}));
  EXPECT_EQ(g.topics.at("abs/cooked").writers, (std::set<std::string>{"relay"}));
  EXPECT_EQ(g.topics.at("abs/cooked").readers, (std::set<std::string>{"viewer"}));
  EXPECT_TRUE(g.topics.at("p/extra").writers.empty());
  EXPECT_EQ(g.undeclared, (std::set<std::string>{"legacy"}));
  const auto text = graph_text(g, spec);
  EXPECT_THAT(text, HasSubstr("p/extra     (nobody)"));
  EXPECT_THAT(text, HasSubstr("not drawn (no inputs: or outputs: in the file): legacy"));
  const auto dot = graph_dot(g, spec);
  EXPECT_THAT(dot, HasSubstr("\"cam\" -> \"topic:p/raw\";"));
  EXPECT_THAT(dot, HasSubstr("\"topic:abs/cooked\" -> \"viewer\";"));

  EXPECT_THAT(error("components: [{name: a, executable: sh, inputs: [in], remap: {out: x}}]"),
              HasSubstr("components[0].remap.out: 'out' is not one of the declared inputs or outputs"));
  EXPECT_THAT(error("components: [{name: a, executable: sh, outputs: ['bad name']}]"),
              HasSubstr("role 'bad name' must be a non-empty name"));
}

TEST(CommandLine, MinimalAndFull) {
  ComponentSpec c;
  c.name = "probe";
  c.executable = "/opt/daf/bin/daf_probe";
  EXPECT_EQ(command_line(c), (std::vector<std::string>{"/opt/daf/bin/daf_probe", "--name", "probe"}));
  c.config_file = "/etc/probe.yaml";
  c.params = {{"count", "5"}};
  c.remap = {{"frames", "/cam"}};
  c.args = {"-v"};
  EXPECT_EQ(command_line(c), (std::vector<std::string>{"/opt/daf/bin/daf_probe", "--name", "probe", "--config",
                                                       "/etc/probe.yaml", "--set", "count=5", "--remap",
                                                       "frames=/cam", "-v"}));
}

}  // namespace
}  // namespace daf::launch
