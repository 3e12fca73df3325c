#include "deckland/app/yaml_config.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace deckland::app {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlConfig, ReadsValuesAndKeepsDefaults) {
  YamlMap root =
      YamlMap::load_string("sea:\n  amplitude_m: 0.8\n  model: pms\nseed: 42\n", "s.yaml");
  YamlMap sea = root.map("sea");
  double amp = 0.5, period = 5.0;
  std::string model = "cwr";
  std::uint64_t seed = 1;
  sea.number("amplitude_m", amp, 0.0, 4.0);
  sea.number("period_s", period, 1.0, 20.0);
  sea.choice("model", model, {"cwr", "pms"});
  root.seed("seed", seed);
  sea.finish();
  root.finish();
  EXPECT_DOUBLE_EQ(amp, 0.8);
  EXPECT_DOUBLE_EQ(period, 5.0);
  EXPECT_EQ(model, "pms");
  EXPECT_EQ(seed, 42u);
}

TEST(YamlConfig, OutOfRangeNamesFileLineKeyExpectedAndFound) {
  YamlMap root = YamlMap::load_string("sea:\n  amplitude_m: -1\n", "x.yaml");
  YamlMap sea = root.map("sea");
  double amp = 0.5;
  const std::string msg = error_of([&] { sea.number("amplitude_m", amp, 0.0, 4.0); });
  EXPECT_EQ(msg, "x.yaml:2: sea.amplitude_m: expected a number in [0, 4], got '-1'");
  EXPECT_DOUBLE_EQ(amp, 0.5);
}

TEST(YamlConfig, WrongTypeAndBadChoice) {
  YamlMap root = YamlMap::load_string("a: [1, 2]\nb: foo\nc: 1.5\nd: maybe\n", "t.yaml");
  double a = 0;
  std::string b;
  int c = 0;
  bool d = false;
  EXPECT_EQ(error_of([&] { root.number("a", a, 0, 1); }),
            "t.yaml:1: a: expected a number in [0, 1], got a list of 2 items");
  EXPECT_EQ(error_of([&] {
              root.choice("b", b, {"cwr", "pms"});
            }),
            "t.yaml:2: b: expected one of cwr|pms, got 'foo'");
  EXPECT_EQ(error_of([&] { root.integer("c", c, 0, 10); }),
            "t.yaml:3: c: expected an integer in [0, 10], got '1.5'");
  EXPECT_EQ(error_of([&] { root.boolean("d", d); }),
            "t.yaml:4: d: expected true or false, got 'maybe'");
}

TEST(YamlConfig, UnknownKeyIsRejectedByFinish) {
  YamlMap root = YamlMap::load_string("sea:\n  amplitude_m: 1\n  amplitud: 2\n", "u.yaml");
  YamlMap sea = root.map("sea");
  double amp = 0;
  sea.number("amplitude_m", amp, 0, 4);
  EXPECT_EQ(error_of([&] { sea.finish(); }),
            "u.yaml:3: sea.amplitud: expected a known key, got an unknown key 'amplitud'");
}

TEST(YamlConfig, InvalidYamlAndNonMappingTopLevel) {
  EXPECT_NE(error_of([] { YamlMap::load_string("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml:"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              YamlMap::load_string("- 1\n- 2\n", "list.yaml");
            }).find("expected a mapping at the top level"),
            std::string::npos);
  EXPECT_NE(error_of([] { YamlMap::load_file("/nonexistent/deckland.yaml"); }).find("cannot open"),
            std::string::npos);
}

// Found by fuzzing the loaders (fuzz/, README "Fuzzing and sanitizers"): each of these used to
// escape as a yaml-cpp or nlohmann exception, or to load as an empty file.
TEST(YamlConfig, KeysStringsAndFilesThatAreNotWhatTheyShouldBe) {
  EXPECT_NE(error_of([] {
              YamlMap::load_string("[a, b]: 1\n", "k.yaml");
            }).find("k.yaml:1: top level: expected keys that are strings, got a list of 2 items"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              YamlMap::load_string("sea: {~: 1}\n", "k.yaml").map("sea");
            }).find("sea: expected keys that are strings, got nothing (null)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              std::string name;
              YamlMap::load_string("name: a\xff b\n", "u.yaml").string("name", name);
            }).find("u.yaml:1: name: expected a UTF-8 string"),
            std::string::npos);
  std::string ok;
  YamlMap::load_string("name: \"\u00e9t\u00e9 \u2192 \U0001F6A2\"\n", "u.yaml").string("name", ok);
  EXPECT_EQ(ok, "\u00e9t\u00e9 \u2192 \U0001F6A2");
  EXPECT_NE(error_of([] { YamlMap::load_file(DECKLAND_SOURCE_DIR); }).find("got a directory"),
            std::string::npos);
  // An override's own mappings are named by the override.
  YamlMap root = YamlMap::load_string("name: x\n", "o.yaml");
  root.apply_override("randomize.usv.start.x_m=[-5, 5]");
  std::vector<double> lohi;
  EXPECT_NE(error_of([&] {
              root.map("randomize").numbers("usv", lohi, 2, -10, 10);
            }).find("--set randomize.usv.start.x_m=[-5, 5]: randomize.usv: expected a list"),
            std::string::npos);
}

TEST(YamlConfig, OverridesApplyBeforeReading) {
  YamlMap root = YamlMap::load_string("sea:\n  amplitude_m: 0.5\n", "o.yaml");
  root.apply_override("sea.amplitude_m=0.9");
  root.apply_override("usv.speed_mps=2");
  double amp = 0, speed = 0;
  root.map("sea").number("amplitude_m", amp, 0, 4);
  root.map("usv").number("speed_mps", speed, 0, 10);
  EXPECT_DOUBLE_EQ(amp, 0.9);
  EXPECT_DOUBLE_EQ(speed, 2.0);
  EXPECT_FALSE(error_of([&] { root.apply_override("novalue"); }).empty());
  EXPECT_FALSE(error_of([&] { root.apply_override("sea.amplitude_m.x=1"); }).empty());
}

TEST(YamlConfig, ListsOfMapsAndPoints) {
  YamlMap root = YamlMap::load_string(
      "groups:\n  - name: a\n  - name: b\n    extra: 1\npath: [[0, 0], [10, 0], [10, 10]]\n",
      "g.yaml");
  auto groups = root.list_of_maps("groups");
  ASSERT_EQ(groups.size(), 2u);
  std::string name;
  groups[0].string("name", name);
  EXPECT_EQ(name, "a");
  groups[0].finish();
  groups[1].string("name", name);
  EXPECT_EQ(error_of([&] { groups[1].finish(); }),
            "g.yaml:4: groups[1].extra: expected a known key, got an unknown key 'extra'");
  std::vector<std::array<double, 2>> pts;
  root.points2("path", pts);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[2][1], 10.0);
}

}  // namespace
}  // namespace deckland::app

namespace deckland::app {
namespace {

// Reading one key must never disturb another (yaml-cpp's Node::operator= writes through).
TEST(YamlConfig, ReadingSiblingsLeavesTheDocumentIntact) {
  YamlMap root = YamlMap::load_string("a:\n  v: 1\nb:\n  v: 2\n", "s.yaml");
  double a = 0, b = 0, a2 = 0;
  root.map("a").number("v", a, 0, 10);
  root.map("b").number("v", b, 0, 10);
  root.map("a").number("v", a2, 0, 10);
  EXPECT_DOUBLE_EQ(a, 1.0);
  EXPECT_DOUBLE_EQ(b, 2.0);
  EXPECT_DOUBLE_EQ(a2, 1.0);
}

}  // namespace
}  // namespace deckland::app

namespace deckland::app {
namespace {

// An overridden value has no line in the file: its errors name the override instead.
TEST(YamlConfig, ErrorsInOverriddenKeysNameTheOverride) {
  YamlMap root = YamlMap::load_string("sea:\n  amplitude_m: 0.5\n  period_s: 5\n", "o.yaml");
  root.apply_override("sea.amplitude_m=-2");
  root.apply_override("usv={speed_mps: 1, sped: 2}", "c.yaml:7: groups[0].set");
  YamlMap sea = root.map("sea");
  double amp = 0, period = 0, speed = 0;
  EXPECT_EQ(error_of([&] { sea.number("amplitude_m", amp, 0, 4); }),
            "--set sea.amplitude_m=-2: sea.amplitude_m: expected a number in [0, 4], got '-2'");
  sea.number("period_s", period, 0, 30);  // not overridden: still file:line
  EXPECT_EQ(error_of([&] { sea.number("period_s", period, 10, 30); }),
            "o.yaml:3: sea.period_s: expected a number in [10, 30], got '5'");
  YamlMap usv = root.map("usv");
  usv.number("speed_mps", speed, 0, 10);
  EXPECT_DOUBLE_EQ(speed, 1.0);
  EXPECT_EQ(error_of([&] { usv.finish(); }),
            "c.yaml:7: groups[0].set: usv.sped: expected a known key, got an unknown key 'sped'");
}

}  // namespace
}  // namespace deckland::app
