#include <gtest/gtest.h>

#include <fstream>

#include "daf/config/config.hpp"

using daf::config::Config;
using daf::config::ConfigError;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Config, TypedAccessAndDefaults) {
  const auto c = Config::parse("rate: 30.5\ncount: 7\nname: cam\nflag: true\nlist: [a, b]\n", "inline.yaml");
  EXPECT_DOUBLE_EQ(c.get<double>("rate"), 30.5);
  EXPECT_EQ(c.get<int>("count"), 7);
  EXPECT_EQ(c.get<unsigned>("count"), 7u);
  EXPECT_EQ(c.get<std::string>("name"), "cam");
  EXPECT_TRUE(c.get<bool>("flag"));
  EXPECT_EQ(c.get<std::vector<std::string>>("list"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.get_or<int>("missing", 3), 3);
  EXPECT_TRUE(c.has("rate"));
  EXPECT_FALSE(c.has("missing"));
}

TEST(Config, ErrorsNameFileAndKeyPath) {
  const auto c = Config::parse("qos:\n  depth: deep\nn: -2\nsub: {a: 1}\n", "conf/x.yaml");
  EXPECT_EQ(error_of([&] { c.child("qos").get<int>("depth"); }),
            "conf/x.yaml: qos.depth: expected an integer, got 'deep'");
  EXPECT_EQ(error_of([&] { c.get<int>("absent"); }), "conf/x.yaml: absent: missing required key");
  EXPECT_EQ(error_of([&] { c.get<unsigned>("n"); }), "conf/x.yaml: n: expected a non-negative integer, got '-2'");
  EXPECT_EQ(error_of([&] { c.get<int>("sub"); }), "conf/x.yaml: sub: expected an integer");
}

TEST(Config, RequireOnlyCatchesMistypedKeys) {
  const auto c = Config::parse("rate_hz: 3\nrat_hz: 4\n", "c.yaml");
  EXPECT_EQ(error_of([&] { c.require_only({"rate_hz", "count"}); }),
            "c.yaml: rat_hz: unknown key (expected one of: rate_hz, count)");
  EXPECT_EQ(error_of([&] { Config::parse("rate_hz: 3\n", "c.yaml").require_only({"rate_hz"}); }), "no error");
}

// Found by tests/fuzz/fuzz_config: a list or map as a key made keys() throw
// yaml-cpp's own exception, which no caller expects.
TEST(Config, AKeyThatIsNotAPlainNameIsAConfigError) {
  const auto c = Config::parse("? [a, b]\n: 1\n", "k.yaml");
  const auto msg = error_of([&] { c.require_only({"a"}); });
  EXPECT_EQ(msg.rfind("k.yaml", 0), 0u) << msg;
  EXPECT_NE(msg.find("a key that is not a plain name"), std::string::npos) << msg;
}

TEST(Config, MalformedYamlNamesTheLine) {
  const auto msg = error_of([] { Config::parse("a: 1\nb: [1, 2\n", "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
  EXPECT_EQ(error_of([] { Config::parse("- 1\n- 2\n", "list.yaml"); }), "list.yaml: expected a map at the top level");
  EXPECT_EQ(error_of([] { Config::load_file("/nonexistent/file.yaml"); }), "/nonexistent/file.yaml: cannot open file");
}

TEST(Config, SetPathOverridesAndCreatesNestedKeys) {
  auto c = Config::parse("a: 1\nq: {depth: 2}\n", "s.yaml");
  c.set_path("a", "5");
  c.set_path("q.depth", "9");
  c.set_path("new.deep.key", "text");
  c.set_path("list", "[1, 2, 3]");
  EXPECT_EQ(c.get<int>("a"), 5);
  EXPECT_EQ(c.child("q").get<int>("depth"), 9);
  EXPECT_EQ(c.child("new").child("deep").get<std::string>("key"), "text");
  EXPECT_EQ(c.get<std::vector<int>>("list"), (std::vector<int>{1, 2, 3}));
  EXPECT_NE(error_of([&] { c.set_path("a.b", "1"); }).find("'a' is not a map"), std::string::npos);
}

TEST(Config, ElementsCarryTheirIndex) {
  const auto c = Config::parse("items:\n  - {n: 1}\n  - {n: x}\n", "e.yaml");
  const auto items = c.child("items").elements();
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].get<int>("n"), 1);
  EXPECT_EQ(error_of([&] { items[1].get<int>("n"); }), "e.yaml: items[1].n: expected an integer, got 'x'");
}

}  // namespace
