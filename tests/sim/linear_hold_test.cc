// The linear hold (sim/linear_hold.h) against the simulated one, on every paper example and both
// racks: the station's verdict (band margins, peaks, transient figures) from a run whose hold
// after the maneuver is propagated by the linear model equals, to the documented tolerances, the
// verdict of the same run simulated throughout (station.hold = "simulate"); and where the hold is
// not linear (realism), it is simulated and says why.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json RunSummary(const fs::path& dir, const std::string& args) {
  const CliResult r = RunCli("run " + args + " --quiet --out " + dir.string());
  EXPECT_EQ(r.status, 0) << args << ": " << r.output;
  return json::parse(ReadText(dir / "summary.json"));
}

// |a - b| <= rel max(|a|, |b|), or both rounding zeros (an axis the planar arms never excite:
// below 1e-9 µg).
void ExpectRelative(double a, double b, double rel, const std::string& what) {
  if (std::abs(a) < 1e-9 && std::abs(b) < 1e-9) return;
  EXPECT_LE(std::abs(a - b), rel * std::max(std::abs(a), std::abs(b)))
      << what << ": " << a << " vs " << b;
}

class LinearHoldTest : public ::testing::TestWithParam<std::tuple<int, std::string>> {};

TEST_P(LinearHoldTest, VerdictEqualsTheSimulatedHolds) {
  const auto& [example, rack] = GetParam();
  const std::string args = fmt::format(
      "example{} --planner unoptimized --base station --set "
      "'station.rack=\"{}\"'",
      example, rack);
  const fs::path dir = FreshDir("basereact_linear_hold_", fmt::format("{}_{}", example, rack));
  const json linear = RunSummary(dir / "linear", args);
  const json simulated = RunSummary(dir / "simulate", args + " --set 'station.hold=\"simulate\"'");
  ASSERT_EQ(linear["hold"]["method"], "linear") << linear["hold"].dump();
  EXPECT_EQ(simulated["hold"]["method"], "simulate");
  EXPECT_GT(linear["hold"]["linear_ticks"].get<long>(), 90000);
  for (const auto& [site, l] : linear["station"]["sites"].items()) {
    const json& s = simulated["station"]["sites"][site];
    EXPECT_EQ(l["compliant"], s["compliant"]) << site;
    ExpectRelative(l["peak_ug"], s["peak_ug"], 1e-3, site + " peak_ug");
    ExpectRelative(l["transient_margin_db"], s["transient_margin_db"], 1e-3,
                   site + " transient_margin_db");
    for (int i = 0; i < 3; ++i) {
      ExpectRelative(l["transient_peak_ug"][i], s["transient_peak_ug"][i], 1e-3,
                     site + " transient_peak_ug");
      ExpectRelative(l["transient_integral_ug_s"][i], s["transient_integral_ug_s"][i], 1e-3,
                     site + " transient_integral_ug_s");
    }
    ASSERT_EQ(l["bands"].size(), s["bands"].size()) << site;
    for (size_t k = 0; k < l["bands"].size(); ++k) {
      const json &a = l["bands"][k]["margin_db"], &b = s["bands"][k]["margin_db"];
      if (a.is_null() || b.is_null()) {
        EXPECT_EQ(a.is_null(), b.is_null()) << site << " band " << k;
        continue;
      }
      EXPECT_NEAR(a.get<double>(), b.get<double>(), 0.1)
          << site << " band " << l["bands"][k]["center_hz"];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, LinearHoldTest,
                         ::testing::Combine(::testing::Range(1, 7),
                                            ::testing::Values("hard", "isolated")),
                         [](const auto& info) {
                           return fmt::format("example{}_{}", std::get<0>(info.param),
                                              std::get<1>(info.param));
                         });

// Under realism the hold is not linear (noise, quantization, friction): it is simulated, and the
// summary says why.
TEST(LinearHoldFallbackTest, RealismIsSimulated) {
  const fs::path dir = FreshDir("basereact_linear_hold_", "realism");
  const json j = RunSummary(dir,
                            "example1 --planner unoptimized --base station --set "
                            "'realism.preset=\"flight\"'");
  EXPECT_EQ(j["hold"]["method"], "simulate");
  EXPECT_NE(j["hold"]["reason"].get<std::string>().find("realism"), std::string::npos)
      << j["hold"].dump();
}

}  // namespace
}  // namespace basereact
