#include "daf/config/config.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "daf/config/joined.hpp"

namespace daf::config {

namespace detail {
template <> const char* type_name<bool>() { return "a boolean"; }
template <> const char* type_name<int>() { return "an integer"; }
template <> const char* type_name<long>() { return "an integer"; }
template <> const char* type_name<long long>() { return "an integer"; }
template <> const char* type_name<unsigned>() { return "a non-negative integer"; }
template <> const char* type_name<unsigned long>() { return "a non-negative integer"; }
template <> const char* type_name<unsigned long long>() { return "a non-negative integer"; }
template <> const char* type_name<unsigned short>() { return "a non-negative integer"; }
template <> const char* type_name<float>() { return "a number"; }
template <> const char* type_name<double>() { return "a number"; }
template <> const char* type_name<std::string>() { return "a string"; }
template <> const char* type_name<std::vector<std::string>>() { return "strings"; }
template <> const char* type_name<std::vector<double>>() { return "numbers"; }
template <> const char* type_name<std::vector<int>>() { return "integers"; }
}  // namespace detail

Config::Config(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

Config Config::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file);
}

Config Config::parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": expected a map at the top level");
  return Config(root, source);
}

std::string Config::where(const std::string& key) const {
  std::string p = path_;
  if (!key.empty()) p += (p.empty() ? "" : ".") + key;
  return source_ + (p.empty() ? "" : ": " + p);
}

void Config::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(where(key) + ": " + what);
}

bool Config::has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

Config Config::child(const std::string& key) const {
  if (!has(key)) fail(key, "missing required key");
  const YAML::Node value = node_[key];
  if (!value.IsMap() && !value.IsSequence()) fail(key, "expected a map or a list");
  return Config(value, source_, path_.empty() ? key : path_ + "." + key);
}

Config Config::child_or_empty(const std::string& key) const {
  if (!has(key)) return Config(YAML::Node(YAML::NodeType::Map), source_, path_.empty() ? key : path_ + "." + key);
  return child(key);
}

std::vector<Config> Config::elements() const {
  if (!node_.IsSequence()) throw ConfigError(where() + ": expected a list");
  std::vector<Config> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], source_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) {
    // YAML allows a map or a list as a key ("? [a, b]: 1"); no config has one
    // (found by tests/fuzz: as<std::string> threw past every handler).
    if (!kv.first.IsScalar()) throw ConfigError(where() + ": a key that is not a plain name (a list or map used as a key)");
    out.push_back(kv.first.Scalar());
  }
  return out;
}

void Config::require_only(std::initializer_list<const char*> allowed) const {
  require_only(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void Config::require_only(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) throw ConfigError(where() + ": expected a map");
  for (const auto& key : keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    fail(key, "unknown key (expected one of: " + joined(allowed) + ")");
  }
}

void Config::set_path(const std::string& dotted_key, const std::string& value) {
  if (dotted_key.empty()) throw ConfigError(source_ + ": empty key in setting '=" + value + "'");
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    parsed = YAML::Node(value);
  }
  // yaml-cpp nodes are handles: walk down with copies that alias the tree.
  std::vector<std::string> parts;
  std::stringstream ss(dotted_key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  std::vector<YAML::Node> chain{node_};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap() && !next.IsNull())
      throw ConfigError(where(dotted_key) + ": '" + parts[i] + "' is not a map");
    if (!next || next.IsNull()) chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(chain.back()[parts[i]]);
  }
  chain.back()[parts.back()] = parsed;
}

}  // namespace daf::config
