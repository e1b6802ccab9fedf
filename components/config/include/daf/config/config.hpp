#pragma once
// YAML configuration with typed access. Every error names the file and the
// full key path ("config/launch/demo.yaml: components[1].restart: ...").
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "daf/config/config_error.hpp"

namespace daf::config {

class Config {
 public:
  Config() : node_(YAML::NodeType::Map) {}
  Config(YAML::Node node, std::string source, std::string path = "");

  // Loads a YAML file; an empty document is an empty map.
  static Config load_file(const std::string& file);
  // Parses YAML text; `source` names it in errors.
  static Config parse(const std::string& text, const std::string& source);

  bool has(const std::string& key) const;
  // A required key of type T.
  template <class T> T get(const std::string& key) const;
  // An optional key of type T with a default.
  template <class T> T get_or(const std::string& key, const T& fallback) const;
  // A required nested map or sequence.
  Config child(const std::string& key) const;
  // A nested map or sequence, or an empty map when absent.
  Config child_or_empty(const std::string& key) const;
  // Elements of a sequence, each with its index in the path.
  std::vector<Config> elements() const;
  // Keys of a map, in file order.
  std::vector<std::string> keys() const;

  // Rejects keys not in `allowed`, so a mistyped key is an error, not a silent default.
  void require_only(std::initializer_list<const char*> allowed) const;
  void require_only(const std::vector<std::string>& allowed) const;

  // Sets "a.b.c" to a YAML scalar parsed from `value` (for --set key=value).
  void set_path(const std::string& dotted_key, const std::string& value);

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_null() const { return !node_ || node_.IsNull(); }
  const YAML::Node& node() const { return node_; }
  const std::string& source() const { return source_; }
  // "file: path.key" as used in error messages.
  std::string where(const std::string& key = "") const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
};

namespace detail {
template <class T> const char* type_name();
}

template <class T>
T Config::get(const std::string& key) const {
  if (!node_.IsMap() || !node_[key]) fail(key, "missing required key");
  const YAML::Node value = node_[key];
  if constexpr (std::is_same_v<T, std::vector<std::string>> || std::is_same_v<T, std::vector<double>> ||
                std::is_same_v<T, std::vector<int>>) {
    if (!value.IsSequence()) fail(key, std::string("expected a list of ") + detail::type_name<T>());
  } else if (!value.IsScalar()) {
    fail(key, std::string("expected ") + detail::type_name<T>());
  }
  try {
    if constexpr (std::is_same_v<T, bool>) {
      return value.as<bool>();
    } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
      const auto v = value.as<long long>();
      if (v < 0) fail(key, "expected a non-negative integer, got '" + value.Scalar() + "'");
      return static_cast<T>(v);
    } else {
      return value.as<T>();
    }
  } catch (const YAML::Exception&) {
    fail(key, std::string("expected ") + detail::type_name<T>() + ", got '" +
                  (value.IsScalar() ? value.Scalar() : std::string("a structure")) + "'");
  }
}

template <class T>
T Config::get_or(const std::string& key, const T& fallback) const {
  if (!node_.IsMap() || !node_[key] || node_[key].IsNull()) return fallback;
  return get<T>(key);
}

}  // namespace daf::config
