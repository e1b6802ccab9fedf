#include "launch_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "daf/config/config.hpp"
#include "daf/runtime/dds_names.hpp"
#include "daf/config/config_error.hpp"
#include "daf/config/joined.hpp"

namespace daf::launch {

namespace fs = std::filesystem;
using config::Config;
using config::ConfigError;

namespace {

bool is_executable_file(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

fs::path absolute_normal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

std::vector<std::string> path_dirs() {
  const char* env = std::getenv("PATH");
  std::stringstream ss(env ? env : "/usr/local/bin:/usr/bin:/bin");
  std::vector<std::string> dirs;
  // An empty PATH entry means the current directory, as for execvp.
  for (std::string dir; std::getline(ss, dir, ':');) dirs.push_back(dir.empty() ? "." : dir);
  return dirs;
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

bool valid_env_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

// A path is relative to the launch file's directory; a bare name is searched.
std::string resolve_executable(const Config& c, const std::string& exe, const fs::path& base,
                               const std::vector<std::string>& search_dirs) {
  if (exe.empty()) c.fail("executable", "must not be empty");
  if (exe.find('/') != std::string::npos) {
    const fs::path p = absolute_normal(fs::path(exe).is_absolute() ? fs::path(exe) : base / exe);
    std::error_code ec;
    if (!fs::exists(p, ec)) c.fail("executable", "'" + p.string() + "' does not exist");
    if (!is_executable_file(p)) c.fail("executable", "'" + p.string() + "' is not an executable file");
    return p.string();
  }
  for (const auto& dirs : {search_dirs, path_dirs()})
    for (const auto& dir : dirs)
      if (is_executable_file(fs::path(dir) / exe)) return absolute_normal(fs::path(dir) / exe).string();
  const auto where = config::joined(search_dirs);
  c.fail("executable", "'" + exe + "' not found in " + (where.empty() ? "" : where + " or ") + "PATH");
}

// Would this text, unquoted, read back as something other than a string?
bool plain_reads_typed(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (!n || n.IsNull()) return true;
    if (!n.IsScalar()) return false;  // the emitter quotes these itself
    bool b = false;
    double d = 0;
    return YAML::convert<bool>::decode(n, b) || YAML::convert<double>::decode(n, d);
  } catch (const YAML::Exception&) {
    return false;
  }
}

// Flow text that reads back as the same value, keeping quoted numbers strings.
void emit_flow(YAML::Emitter& out, const YAML::Node& n) {
  if (n.IsSequence()) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& e : n) emit_flow(out, e);
    out << YAML::EndSeq;
  } else if (n.IsMap()) {
    out << YAML::Flow << YAML::BeginMap;
    for (const auto& kv : n) {
      out << YAML::Key;
      emit_flow(out, kv.first);
      out << YAML::Value;
      emit_flow(out, kv.second);
    }
    out << YAML::EndMap;
  } else if (n.IsScalar()) {
    if (n.Tag() == "!" && plain_reads_typed(n.Scalar()))
      out << YAML::DoubleQuoted << n.Scalar();
    else
      out << n.Scalar();
  } else {
    out << YAML::Null;
  }
}

std::string flow_text(const YAML::Node& n) {
  YAML::Emitter out;
  emit_flow(out, n);
  return out.c_str();
}

// Nested maps become dotted keys, so {qos: {depth: 4}} is --set qos.depth=4.
void flatten(const Config& params, const YAML::Node& node, const std::string& prefix, KeyValues& out) {
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) params.fail(prefix + "?", "keys must be plain scalars");
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsMap() && kv.second.size() > 0)
      flatten(params, kv.second, key + ".", out);
    else
      out.emplace_back(key, flow_text(kv.second));
  }
}

Config map_or_empty(const Config& c, const std::string& key) {
  const Config m = c.child_or_empty(key);
  if (!m.is_map()) c.fail(key, "expected a map");
  return m;
}

KeyValues string_map(const Config& c, const std::string& key) {
  const Config m = map_or_empty(c, key);
  KeyValues out;
  for (const auto& k : m.keys()) out.emplace_back(k, m.get<std::string>(k));
  return out;
}

RestartPolicy parse_restart(const Config& c) {
  const auto s = c.get_or<std::string>("restart", "never");
  if (s == "never") return RestartPolicy::Never;
  if (s == "on-failure") return RestartPolicy::OnFailure;
  c.fail("restart", "expected one of never, on-failure, got '" + s + "'");
}

double non_negative(const Config& c, const std::string& key, double fallback) {
  const double v = c.get_or<double>(key, fallback);
  if (!std::isfinite(v) || v < 0) c.fail(key, "expected a non-negative number of seconds");
  return v;
}

// A declared role list (inputs: or outputs:), if the key is there.
std::optional<std::vector<std::string>> roles(const Config& c, const std::string& key) {
  if (!c.has(key)) return std::nullopt;
  auto list = c.get<std::vector<std::string>>(key);
  for (const auto& r : list)
    if (r.empty() || runtime::bad_prefix_char(r) || r.front() == '/')
      c.fail(key, "role '" + r + "' must be a non-empty name of letters, digits, '_' and '/'");
  return list;
}

bool has(const std::optional<std::vector<std::string>>& list, const std::string& role) {
  return list && std::find(list->begin(), list->end(), role) != list->end();
}

ComponentSpec parse_component(const Config& c, const fs::path& base, const std::vector<std::string>& search_dirs) {
  c.require_only({"name", "executable", "config", "params", "remap", "args", "env", "restart", "max_restarts",
                  "backoff", "required", "shutdown_on_exit", "host", "inputs", "outputs"});
  ComponentSpec s;
  s.name = c.get<std::string>("name");
  if (!valid_name(s.name)) c.fail("name", "'" + s.name + "' must match [A-Za-z0-9_-]+");
  s.executable = resolve_executable(c, c.get<std::string>("executable"), base, search_dirs);
  if (c.has("config")) {
    const fs::path p = absolute_normal(base / c.get<std::string>("config"));
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) c.fail("config", "file '" + p.string() + "' does not exist");
    s.config_file = p.string();
  }
  const Config params = map_or_empty(c, "params");
  flatten(params, params.node(), "", s.params);
  s.remap = string_map(c, "remap");
  s.env = string_map(c, "env");
  for (const auto& [k, v] : s.env)
    if (!valid_env_name(k)) c.fail("env." + k, "not a valid environment variable name");
  s.args = c.get_or<std::vector<std::string>>("args", {});
  s.inputs = roles(c, "inputs");
  s.outputs = roles(c, "outputs");
  for (const auto& [role, topic] : s.remap)
    if ((s.inputs || s.outputs) && !has(s.inputs, role) && !has(s.outputs, role))
      c.fail("remap." + role, "'" + role + "' is not one of the declared inputs or outputs");
  s.restart = parse_restart(c);
  s.max_restarts = c.get_or<int>("max_restarts", s.max_restarts);
  if (s.max_restarts < 0) c.fail("max_restarts", "expected a non-negative integer");
  s.backoff_s = non_negative(c, "backoff", s.backoff_s);
  s.required = c.get_or<bool>("required", s.required);
  s.shutdown_on_exit = c.get_or<bool>("shutdown_on_exit", s.shutdown_on_exit);
  s.host = c.get_or<std::string>("host", "");
  if (!s.host.empty() && !valid_name(s.host)) c.fail("host", "'" + s.host + "' must match [A-Za-z0-9_-]+");
  return s;
}

// "a.b.c.d:port", as ROS_DISCOVERY_SERVER takes it.
bool valid_server(const std::string& text) {
  unsigned a, b, c, d, port;
  char tail;
  return std::sscanf(text.c_str(), "%u.%u.%u.%u:%u%c", &a, &b, &c, &d, &port, &tail) == 5 && a < 256 && b < 256 && c < 256 &&
         d < 256 && port > 0 && port < 65536;
}

// The file wins over DAF_DOMAIN_ID, which wins over 0.
int parse_domain_id(const Config& root) {
  if (root.has("domain_id")) {
    const int id = root.get<int>("domain_id");
    if (id < 0 || id > kMaxDomainId)
      root.fail("domain_id", "expected an integer 0.." + std::to_string(kMaxDomainId) + ", got '" +
                                 std::to_string(id) + "'");
    return id;
  }
  const char* env = std::getenv("DAF_DOMAIN_ID");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long id = std::strtol(env, &end, 10);
  if (*end != '\0' || id < 0 || id > kMaxDomainId)
    root.fail("domain_id (from DAF_DOMAIN_ID)",
              "expected an integer 0.." + std::to_string(kMaxDomainId) + ", got '" + env + "'");
  return static_cast<int>(id);
}

}  // namespace

LaunchSpec load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs) {
  return parse_launch(Config::load_file(file), file, search_dirs);
}

LaunchSpec parse_launch(const Config& root, const std::string& file, const std::vector<std::string>& search_dirs) {
  root.require_only({"domain_id", "topic_prefix", "transport", "security", "discovery_server", "stop_timeout", "frame_bytes",
                     "components"});
  LaunchSpec spec;
  spec.file = file;
  spec.domain_id = parse_domain_id(root);
  if (const char* p = std::getenv("DAF_TOPIC_PREFIX"); p && *p) spec.topic_prefix = p;  // the file wins over the environment
  spec.topic_prefix = root.get_or<std::string>("topic_prefix", spec.topic_prefix);
  if (const char c = runtime::bad_prefix_char(spec.topic_prefix))
    root.fail("topic_prefix", "'" + spec.topic_prefix + "' holds '" + std::string(1, c) +
                                  "': DDS topic names take only letters, digits, '_' and '/'");
  if (const char* t = std::getenv("DAF_TRANSPORT"); t && *t) spec.transport = t;  // dafctl --transport
  spec.transport = root.get_or<std::string>("transport", spec.transport);
  if (!runtime::is_transport(spec.transport))
    root.fail("transport", std::string("expected one of ") + runtime::kTransports + ", got '" + spec.transport + "'");
  spec.discovery_server = root.get_or<std::string>("discovery_server", "");
  if (!spec.discovery_server.empty() && !valid_server(spec.discovery_server))
    root.fail("discovery_server", "expected IPV4:PORT, got '" + spec.discovery_server + "'");
  const fs::path base = absolute_normal(file).parent_path();
  if (const char* d = std::getenv("DAF_SECURITY_DIR"); d && *d) spec.security_dir = absolute_normal(d).string();  // dafctl --security
  if (root.has("security")) spec.security_dir = (base / root.get<std::string>("security")).lexically_normal().string();
  std::error_code ec;  // a name too long to look up is no directory either (the fuzzer's case), not an exception
  if (!spec.security_dir.empty() && !fs::is_directory(spec.security_dir, ec))
    root.fail("security", "'" + spec.security_dir + "' is not a directory (create it with dafctl security init DIR)");
  spec.stop_timeout_s = non_negative(root, "stop_timeout", spec.stop_timeout_s);
  const auto frame_bytes = root.get_or<long long>("frame_bytes", 0);
  if (const auto why = runtime::frame_bytes_problem(frame_bytes); !why.empty()) root.fail("frame_bytes", why);
  spec.frame_bytes = static_cast<std::uint32_t>(frame_bytes);

  const Config list = root.child("components");
  if (!list.is_sequence()) root.fail("components", "expected a list of components");
  const auto elements = list.elements();
  if (elements.empty()) root.fail("components", "expected at least one component");

  std::map<std::string, std::size_t> seen;  // name -> index, for the duplicate message
  for (std::size_t i = 0; i < elements.size(); ++i) {
    ComponentSpec c = parse_component(elements[i], base, search_dirs);
    const auto [it, fresh] = seen.emplace(c.name, i);
    if (!fresh)
      elements[i].fail("name", "duplicate name '" + c.name + "' (also components[" + std::to_string(it->second) + "])");
    spec.components.push_back(std::move(c));
  }
  return spec;
}

void select_host(LaunchSpec& spec, const std::string& host) {
  std::set<std::string> hosts;
  for (const auto& c : spec.components)
    if (!c.host.empty()) hosts.insert(c.host);
  std::vector<ComponentSpec> mine;
  for (auto& c : spec.components)
    if (c.host == host) mine.push_back(std::move(c));
  if (mine.empty()) {
    const auto names = config::joined(hosts);
    throw config::ConfigError(spec.file + ": no component names host '" + host + "' (hosts: " + (names.empty() ? "none" : names) + ")");
  }
  spec.components = std::move(mine);
}

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  const std::string path(buf, static_cast<std::size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

std::vector<std::string> command_line(const ComponentSpec& c) {
  std::vector<std::string> argv{c.executable, "--name", c.name};
  if (!c.config_file.empty()) argv.insert(argv.end(), {"--config", c.config_file});
  for (const auto& [k, v] : c.params) argv.insert(argv.end(), {"--set", k + "=" + v});
  for (const auto& [role, topic] : c.remap) argv.insert(argv.end(), {"--remap", role + "=" + topic});
  const auto join = [](const std::vector<std::string>& v) { return config::joined(v, ","); };
  if (c.inputs) argv.insert(argv.end(), {"--inputs", join(*c.inputs)});
  if (c.outputs) argv.insert(argv.end(), {"--outputs", join(*c.outputs)});
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  return argv;
}

}  // namespace daf::launch
