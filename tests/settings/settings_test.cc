// Settings declared once (settings/settings.h): parsing, validation and messages come from the
// declaration; every strategy's settings are listed; docs/settings.md is generated from them.
#include "settings/settings.h"

#include <gtest/gtest.h>

#include <any>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "io/scenario.h"
#include "planners/balancing_arm/balancing_arm.h"
#include "planners/base_actuators/base_actuators.h"
#include "planners/global/global.h"
#include "planners/local/local.h"
#include "planners/planners.h"
#include "planners/rns/rns.h"
#include "settings/params.h"
#include "sys/errors.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

enum class Colour { kRed, kGreen };

struct Inner {
  double gain = 0.5;
  static const SettingsDeclaration<Inner>& Declaration() {
    static const SettingsDeclaration<Inner> d = SettingsDeclaration<Inner>("inner").Number(
        "gain", &Inner::gain, Closed(0, 1), "", "a gain");
    return d;
  }
};

struct Toy {
  double weight = 2;
  int count = 3;
  bool flag = false;
  Colour colour = Colour::kRed;
  std::string algorithm = "A";
  std::vector<int> joints;
  std::vector<double> angles;
  int ticks = 10;
  std::string nested_kind = "inner";
  std::any nested;
  Inner inner;
};

const SettingsDeclaration<Toy>& ToyDeclaration() {
  static const SettingsDeclaration<Toy> d =
      SettingsDeclaration<Toy>("toy")
          .Number("weight", &Toy::weight, AtLeast(0), "kg", "a weight")
          .Integer("count", &Toy::count, Closed(1, 5), "", "a count")
          .Bool("flag", &Toy::flag, "a flag")
          .Enum("colour", &Toy::colour, {{Colour::kRed, "red"}, {Colour::kGreen, "green"}},
                "a colour")
          .Rule(
              [](const Toy& t) {
                return t.colour == Colour::kGreen && t.count < 2 ? "green needs count >= 2" : "";
              },
              "green needs count >= 2")
          .Choice("algorithm", &Toy::algorithm, {"A", "B"}, "an algorithm")
          .Integers("joints", &Toy::joints, "joints")
          .Numbers("angles", &Toy::angles, "deg", "angles")
          .Default("model-dependent")
          .Integer("ticks", &Toy::ticks, Closed(1, 1000), "", "ticks")
          .DependentRange([](const Toy& t) { return Closed(2 * t.count, 1000); }, "[2 count, 1000]")
          .String("nested_kind", &Toy::nested_kind, "inner or none")
          .Table(
              "nested", &Toy::nested,
              [](const Toy& t) -> const SettingsSchema* {
                return t.nested_kind == "inner" ? &Inner::Declaration() : nullptr;
              },
              "given with nested_kind = none", "inner's", "nested settings")
          .Include(&Toy::inner, Inner::Declaration());
  return d;
}

Toy ParseToy(const std::string& text) {
  toml::table table = toml::parse(text);
  Params params(&table, "toy.toml");
  return ToyDeclaration().ParseTyped(params);
}

std::string ToyError(const std::string& text) {
  try {
    ParseToy(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SettingsTest, ParsesEveryTypeAndKeepsDefaults) {
  Toy defaults = ParseToy("");
  EXPECT_EQ(defaults.weight, 2);
  EXPECT_EQ(defaults.count, 3);
  EXPECT_EQ(defaults.colour, Colour::kRed);
  ASSERT_TRUE(defaults.nested.has_value());  // parsed from an empty table: its defaults
  EXPECT_EQ(std::any_cast<const Inner&>(defaults.nested).gain, 0.5);

  Toy t = ParseToy(
      "weight = 1.5\ncount = 4\nflag = true\ncolour = 'green'\nalgorithm = 'B'\njoints = [1, 3]\n"
      "angles = [10, 20.5]\nticks = 8\ngain = 0.25\n[nested]\ngain = 0.75\n");
  EXPECT_EQ(t.weight, 1.5);
  EXPECT_EQ(t.count, 4);
  EXPECT_TRUE(t.flag);
  EXPECT_EQ(t.colour, Colour::kGreen);
  EXPECT_EQ(t.algorithm, "B");
  EXPECT_EQ(t.joints, (std::vector<int>{1, 3}));
  EXPECT_EQ(t.angles, (std::vector<double>{10, 20.5}));
  EXPECT_EQ(t.ticks, 8);
  EXPECT_EQ(t.inner.gain, 0.25);  // included keys land in the member
  EXPECT_EQ(std::any_cast<const Inner&>(t.nested).gain, 0.75);
}

TEST(SettingsTest, MessagesNameTheKeyAndItsRange) {
  auto has = [](const std::string& text, const std::string& what) {
    std::string message = ToyError(text);
    EXPECT_NE(message.find(what), std::string::npos) << text << ": " << message;
  };
  has("weight = -1", "toy.toml: key 'weight': must be >= 0");
  has("count = 9", "key 'count': must be an integer in [1, 5]");
  has("count = 2.5", "key 'count': expected an integer");
  has("flag = 1", "key 'flag': expected true or false");
  has("colour = 'blue'", "key 'colour': must be \"red\" or \"green\", not \"blue\"");
  has("algorithm = 'C'", "key 'algorithm': unknown 'C' (choices: A, B)");
  has("joints = [1.5]", "key 'joints': expected an array of integers");
  has("angles = 3", "key 'angles': expected an array of numbers");
  has("gain = 2", "key 'gain': must be in [0, 1]");
  has("speed = 1", "unknown key 'speed'");
  has("[nested]\ngain = 7", "toy.toml nested: key 'gain': must be in [0, 1]");
  has("[nested]\nspeed = 7", "toy.toml nested: unknown key 'speed'");
  // cross-key rules: a rule, a dependent range, a nested schema chosen by another key
  has("colour = 'green'\ncount = 1\nticks = 4", "key 'colour': green needs count >= 2");
  has("count = 5\nticks = 9", "key 'ticks': must be an integer in [10, 1000]");
  EXPECT_EQ(ParseToy("count = 5\nticks = 10").ticks, 10);
  has("nested_kind = 'none'\n[nested]\ngain = 0.1", "key 'nested': given with nested_kind = none");
  EXPECT_FALSE(ParseToy("nested_kind = 'none'").nested.has_value());
}

TEST(SettingsTest, InfoListsEveryKeyWithDefaultAndRange) {
  std::vector<SettingInfo> info = ToyDeclaration().Info();
  ASSERT_EQ(info.size(), 11u);
  EXPECT_EQ(info[0].key, "weight");
  EXPECT_EQ(info[0].default_value, "2");
  EXPECT_EQ(info[0].range, ">= 0");
  EXPECT_EQ(info[0].unit, "kg");
  EXPECT_EQ(info[3].default_value, "\"red\"");
  EXPECT_EQ(info[3].range, "\"red\" or \"green\"; green needs count >= 2");
  EXPECT_EQ(info[4].range, "A, B");
  EXPECT_EQ(info[6].default_value, "model-dependent");
  EXPECT_TRUE(info[6].default_is_note);
  EXPECT_EQ(info[7].range, "[2 count, 1000]");
  EXPECT_EQ(info[10].key, "gain");
}

// Every strategy's documented defaults parse back, as TOML, to its defaults: the listing is
// the struct's truth.
TEST(SettingsTest, EveryStrategyDeclaresItsSettings) {
  for (const PlannerEntry& e : PlannerList()) {
    std::vector<SettingInfo> info = e.settings().Info();
    EXPECT_FALSE(info.empty()) << e.name;
    std::set<std::string> keys;
    std::string text;
    for (const SettingInfo& s : info) {
      EXPECT_TRUE(keys.insert(s.key).second) << e.name << ": " << s.key << " twice";
      EXPECT_FALSE(s.doc.empty()) << e.name << ": " << s.key;
      EXPECT_FALSE(s.default_value.empty()) << e.name << ": " << s.key;
      if (s.type != "table" && !s.default_is_note) text += s.key + " = " + s.default_value + "\n";
    }
    toml::table table = toml::parse(text);
    EXPECT_NO_THROW(ParseSettings(e.settings(), &table, e.name)) << e.name << "\n" << text;
  }
}

TEST(SettingsTest, StrategiesParseToTypedSettings) {
  Scenario s = LoadScenario("example1", {"planner=local", "planners.local.cost=\"integral\"",
                                         "planners.local.continuity=\"acceleration\""});
  ASSERT_NE(SettingsOf<LocalSettings>(*s.strategy_settings), nullptr);
  const auto& local = *SettingsOf<LocalSettings>(*s.strategy_settings);
  EXPECT_EQ(local.cost, LocalCost::kIntegral);
  EXPECT_EQ(local.continuity, LocalContinuity::kAcceleration);

  Scenario g = LoadScenario("example1", {"planner=global", "planners.global.mode=\"free_path\"",
                                         "planners.global.warm_settings.damping=2"});
  ASSERT_NE(SettingsOf<GlobalSettings>(*g.strategy_settings), nullptr);
  const auto& global = *SettingsOf<GlobalSettings>(*g.strategy_settings);
  EXPECT_EQ(global.mode, GlobalMode::kFreePath);
  EXPECT_EQ(std::any_cast<const RnsSettings&>(global.warm_settings).damping, 2);

  Scenario c = LoadScenario(
      "example1",
      {"planner=base-actuators", "base=floating", "planners.base-actuators.devices=\"thrusters\"",
       "planners.base-actuators.arm_planner=\"rns\"", "planners.base-actuators.feedback_gain=0.25",
       "planners.rns.gain=5"});
  ASSERT_NE(SettingsOf<BaseActuatorsSettings>(*c.strategy_settings), nullptr);
  const auto& ba = *SettingsOf<BaseActuatorsSettings>(*c.strategy_settings);
  EXPECT_EQ(ba.devices, BaseDevices::kThrusters);
  EXPECT_EQ(ba.common.cancel.feedback_gain, 0.25);
  EXPECT_EQ(c.arm_planner, "rns");
  EXPECT_EQ(c.variant, "thrusters");
  ASSERT_NE(SettingsOf<RnsSettings>(*c.arm_planner_settings), nullptr);
  EXPECT_EQ(SettingsOf<RnsSettings>(*c.arm_planner_settings)->gain, 5);
  EXPECT_EQ(SettingsOf<LocalSettings>(*c.arm_planner_settings), nullptr);  // typed: no other
}

TEST(SettingsTest, CompensatedRulesComeFromTheDeclaration) {
  auto message = [](const std::vector<std::string>& o) {
    try {
      LoadScenario("example1", o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      message({"planner=balancing-arm", "planners.balancing-arm.arm_planner=\"base-actuators\""})
          .find("key 'arm_planner': must be an arm planner"),
      std::string::npos);
  EXPECT_NE(message({"planner=balancing-arm", "planners.balancing-arm.on_saturation=\"halt\""})
                .find("key 'on_saturation': must be \"continue\" or \"stop\""),
            std::string::npos);
  EXPECT_NE(message({"planner=balancing-arm", "planners.balancing-arm.mass_error=0.1"})
                .find("unknown key 'mass_error'"),  // retired: realism.knowledge.mass_bias
            std::string::npos);
  EXPECT_NE(
      message({"realism.knowledge.mass_bias=-1"}).find("key 'mass_bias': must be in (-1, 10)"),
      std::string::npos);
  EXPECT_NE(message({"realism.ft.noise_n=-0.05"}).find("[realism] ft: key 'noise_n': must be >= 0"),
            std::string::npos);
  EXPECT_NE(message({"realism.preset=\"lab\""}).find("unknown 'lab' (choices: ideal, flight)"),
            std::string::npos);
  EXPECT_NE(message({"realism.physics_substeps=2"}).find("needs control = \"digital\""),
            std::string::npos);
  // a rule of the whole group table, after it is read
  EXPECT_NE(message({"realism.thruster.min_impulse_ns=0.001", "realism.thruster.valve_hz=10"})
                .find("key 'thruster': min_impulse_ns needs control = \"digital\""),
            std::string::npos);
  EXPECT_EQ(message({"realism.thruster.min_impulse_ns=0.001", "realism.thruster.valve_hz=10",
                     "realism.control=\"digital\""}),
            "");
}

// docs/settings.md is `basereact list --settings --markdown`: regenerate it when this fails.
TEST(SettingsTest, DocsAreFresh) {
  std::ifstream in(SourcePath("docs/settings.md"));
  ASSERT_TRUE(in) << "docs/settings.md missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), SettingsDocument())
      << "docs/settings.md is stale: build/basereact list --settings --markdown > docs/settings.md";
}

TEST(SettingsTest, ListPrintsTheSettings) {
  CliResult all = RunCli("list --settings");
  EXPECT_EQ(all.status, 0) << all.output;
  for (const PlannerEntry& e : PlannerList()) {
    EXPECT_NE(all.output.find("[planners." + e.name + "]"), std::string::npos) << e.name;
    for (const SettingInfo& s : e.settings().Info()) {
      EXPECT_NE(all.output.find(s.key), std::string::npos) << e.name << ": " << s.key;
    }
  }
  CliResult one = RunCli("list --settings horizon");
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_NE(one.output.find("accel_weight"), std::string::npos);
  EXPECT_EQ(one.output.find("[planners.local]"), std::string::npos);
  EXPECT_EQ(RunCli("list --settings magic").status, 2);
}

}  // namespace
}  // namespace basereact
