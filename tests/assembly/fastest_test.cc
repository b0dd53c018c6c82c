// `basereact fastest` (docs/fastest.md): the search against known answers, the verdict of a
// summary, the time-scaled path, and the command as a user runs it on the station base.
#include "assembly/fastest.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "model/trajectory.h"
#include "sys/errors.h"
#include "tests/cli_util.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

ProbeVerdict Verdict(bool compliant) {
  ProbeVerdict v;
  v.status = "ok";
  v.compliant = compliant;
  v.margin_db = compliant ? 1 : -1;
  return v;
}

SearchOptions Options(double t_ref, double tol = 0.02) {
  SearchOptions o;
  o.t_ref = t_ref;
  o.tol = tol;
  o.min_duration = t_ref / 16;
  o.max_duration = t_ref * 16;
  return o;
}

// A step: compliant from `threshold` on. The answer complies and the last non-compliant probe
// lies within the tolerance below it, from either side of the first probe.
TEST(FastestSearchTest, FindsAThresholdToTheTolerance) {
  for (double threshold : {0.137, 0.5, 0.9999, 1.0, 3.7, 11.0}) {
    const SearchResult r =
        FindFastest(Options(1.0), [&](double t, bool) { return Verdict(t >= threshold); });
    ASSERT_TRUE(r.fastest) << threshold;
    ASSERT_TRUE(r.last_noncompliant) << threshold;
    EXPECT_GE(*r.fastest, threshold);
    EXPECT_LT(*r.last_noncompliant, threshold);
    EXPECT_LE(*r.fastest - *r.last_noncompliant, 0.02 * *r.fastest) << threshold;
    EXPECT_FALSE(r.gave_up || r.at_min || r.interrupted);
    EXPECT_LE(r.probes.size(), 12u) << "bracketing by 2 then bisecting to 2 %";
    EXPECT_DOUBLE_EQ(r.probes.front().duration, 1.0) << "the first probe is T_ref";
  }
}

TEST(FastestSearchTest, StopsAtTheShortestAndGivesUpAtTheLongest) {
  const SearchResult fast = FindFastest(Options(1.0), [](double, bool) { return Verdict(true); });
  EXPECT_TRUE(fast.at_min);
  ASSERT_TRUE(fast.fastest);
  EXPECT_DOUBLE_EQ(*fast.fastest, 1.0 / 16);

  const SearchResult never = FindFastest(Options(1.0), [](double, bool) { return Verdict(false); });
  EXPECT_TRUE(never.gave_up);
  EXPECT_FALSE(never.fastest);
  ASSERT_TRUE(never.last_noncompliant);
  EXPECT_DOUBLE_EQ(*never.last_noncompliant, 16.0);
  EXPECT_DOUBLE_EQ(never.probes.back().duration, 16.0);
}

// Bisection cannot see a hole in compliance (its probes agree with monotony by construction);
// the checks inside the probed range can.
TEST(FastestSearchTest, ChecksFindNonMonotoneCompliance) {
  // compliant from 0.5 on, except in [0.7, 0.8): the search ends at 0.5 from T_ref = 1
  auto holed = [](double t, bool) { return Verdict(t >= 0.5 && !(t >= 0.7 && t < 0.8)); };
  SearchOptions o = Options(1.0);
  const SearchResult plain = FindFastest(o, holed);
  ASSERT_TRUE(plain.fastest);
  EXPECT_NEAR(*plain.fastest, 0.5, 0.01);
  EXPECT_FALSE(plain.monotone) << "unknown without checks";
  o.checks = 3;  // the first in the widest gap, between 0.5 and 1: at 0.707
  const SearchResult checked = FindFastest(o, holed);
  ASSERT_TRUE(checked.monotone);
  EXPECT_FALSE(*checked.monotone);
  ASSERT_EQ(checked.probes.size(), plain.probes.size() + 3);
  EXPECT_TRUE(checked.probes.back().check);
  const Probe& first_check = checked.probes[plain.probes.size()];
  EXPECT_TRUE(first_check.check);
  EXPECT_NEAR(first_check.duration, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(first_check.verdict.compliant);
  EXPECT_DOUBLE_EQ(*checked.fastest, *plain.fastest) << "checks do not move the answer";

  const SearchResult step = FindFastest(o, [](double t, bool) { return Verdict(t >= 0.5); });
  ASSERT_TRUE(step.monotone);
  EXPECT_TRUE(*step.monotone);
}

TEST(FastestSearchTest, AnInterruptedProbeEndsTheSearch) {
  int calls = 0;
  const SearchResult r = FindFastest(Options(1.0), [&](double, bool) {
    ProbeVerdict v = Verdict(false);
    if (++calls == 2) v.status = "interrupted";
    return v;
  });
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.probes.size(), 2u);
  EXPECT_FALSE(r.fastest);
}

TEST(FastestSearchTest, RejectsBadOptions) {
  auto any = [](double, bool) { return Verdict(true); };
  SearchOptions o = Options(1.0);
  o.tol = 0;
  EXPECT_THROW(FindFastest(o, any), InputError);
  o = Options(1.0);
  o.min_duration = 2;
  EXPECT_THROW(FindFastest(o, any), InputError);
}

nlohmann::json Summary(double near_peak, bool near_ok, double near_band, double near_transient) {
  nlohmann::json near = {{"peak_ug", near_peak},
                         {"compliant", near_ok},
                         {"worst_band_margin_db", near_band},
                         {"transient_margin_db", near_transient}};
  nlohmann::json lab = {{"peak_ug", 5.0},
                        {"compliant", true},
                        {"worst_band_margin_db", 40.0},
                        {"transient_margin_db", 20.0}};
  return {{"status", "ok"}, {"station", {{"sites", {{"near", near}, {"lab", lab}}}}}};
}

TEST(FastestJudgeTest, JudgesEverySiteOrTheNamedOne) {
  const nlohmann::json s = Summary(900, false, 3.0, -0.5);
  ProbeVerdict v = JudgeRun(s, ComplianceLimit::Parse("iss", ""));
  EXPECT_FALSE(v.compliant);
  EXPECT_DOUBLE_EQ(v.margin_db, -0.5);
  EXPECT_EQ(v.worst_site, "near");
  EXPECT_DOUBLE_EQ(v.peak_ug, 900);

  v = JudgeRun(s, ComplianceLimit::Parse("iss", "lab"));
  EXPECT_TRUE(v.compliant);
  EXPECT_DOUBLE_EQ(v.margin_db, 20);

  v = JudgeRun(s, ComplianceLimit::Parse("peak_ug=1000", ""));
  EXPECT_TRUE(v.compliant);
  EXPECT_NEAR(v.margin_db, 20 * std::log10(1000.0 / 900), 1e-12);
  v = JudgeRun(s, ComplianceLimit::Parse("peak_ug=4", "lab"));
  EXPECT_FALSE(v.compliant);

  nlohmann::json failed = s;
  failed["status"] = "failed";
  EXPECT_FALSE(JudgeRun(failed, ComplianceLimit::Parse("iss", "")).compliant);

  nlohmann::json estimate = {{"status", "ok"}, {"station_estimate", s["station"]}};
  EXPECT_FALSE(JudgeRun(estimate, ComplianceLimit::Parse("iss", "")).compliant);
}

TEST(FastestJudgeTest, BadLimitsSitesAndBasesAreBadInput) {
  for (const char* bad :
       {"", "peak", "peak_ug=", "peak_ug=-3", "peak_ug=0", "peak_ug=1x", "isss"}) {
    EXPECT_THROW(ComplianceLimit::Parse(bad, ""), InputError) << bad;
  }
  const nlohmann::json s = Summary(900, false, 3.0, -0.5);
  try {
    JudgeRun(s, ComplianceLimit::Parse("iss", "deck"));
    FAIL() << "an unknown site";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lab, near"), std::string::npos) << e.what();
  }
  EXPECT_THROW(JudgeRun({{"status", "ok"}}, ComplianceLimit::Parse("iss", "")), InputError);
}

// The time-scaled path: the minimum-time shape over any duration, the limits not applied.
TEST(FastestPathTest, TimeScaledKeepsTheShape) {
  const Eigen::Vector3d p0(1, 2, 0), p1(1.5, 2.5, 0);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  CartesianPath::Limits limits;
  limits.linear_accel = 7;
  const CartesianPath reference(p0, R, p1, R, limits);
  limits.time_scaled = true;
  for (double scale : {0.25, 1.0, 3.0}) {
    limits.duration = reference.duration() * scale;
    const CartesianPath scaled(p0, R, p1, R, limits);
    EXPECT_DOUBLE_EQ(scaled.profile().c(), kMinTimeCycloidC);
    EXPECT_NEAR(scaled.PeakLinearAccel(), 7 / (scale * scale), 1e-9 * 7 / (scale * scale));
    for (double u : {0.1, 0.5, 0.8}) {  // the same point of the path at the same fraction
      EXPECT_NEAR((scaled.Evaluate(u * scaled.duration()).p -
                   reference.Evaluate(u * reference.duration()).p)
                      .norm(),
                  0, 1e-12);
    }
  }
  limits.duration = 0;
  EXPECT_THROW(CartesianPath(p0, R, p1, R, limits), std::invalid_argument);
}

// ---- the command, on the station base ------------------------------------------------------

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The answer complies (its probe's own summary says so), the last non-compliant probe lies
// within the tolerance below it, and every probe is a run directory with the time-scaled path.
TEST(FastestCliTest, FindsACompliantDurationOnTheStation) {
  const fs::path out = FreshDir("basereact_fastest_", "cli");
  const CliResult r = RunCli(
      "fastest example1 --planner unoptimized --set 'station.rack=\"hard\"' "
      "--tol 0.2 --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fastest compliant"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(out / "fastest.json");
  ASSERT_EQ(j["status"], "found") << j.dump(1);
  const double fastest = j["fastest_s"], last_bad = j["last_noncompliant_s"];
  EXPECT_LT(last_bad, fastest);
  EXPECT_LE(fastest - last_bad, 0.2 * fastest);
  bool answer_seen = false;
  for (const nlohmann::json& p : j["probes"]) {
    const nlohmann::json summary = ReadJson(out / p["dir"].get<std::string>() / "summary.json");
    EXPECT_NEAR(summary["maneuver_time"].get<double>(), p["duration_s"].get<double>(), 1e-9);
    EXPECT_NEAR(summary["path_c"].get<double>(), kMinTimeCycloidC, 1e-12);
    bool all_sites = true;
    for (const auto& [name, site] : summary["station"]["sites"].items())
      all_sites = all_sites && site["compliant"].get<bool>();
    EXPECT_EQ(all_sites, p["compliant"].get<bool>()) << p.dump();
    if (p["duration_s"] == j["fastest_s"]) answer_seen = answer_seen || all_sites;
    // the logs kept: the answer's and the last non-compliant probe's
    const bool kept =
        p["duration_s"] == j["fastest_s"] || p["duration_s"] == j["last_noncompliant_s"];
    EXPECT_EQ(p["log_kept"].get<bool>(), kept) << p.dump();
    EXPECT_EQ(fs::exists(out / p["dir"].get<std::string>() / "log.csv"), kept) << p.dump();
  }
  EXPECT_TRUE(answer_seen) << "the answer is a compliant probe";
}

TEST(FastestCliTest, BadInputSaysWhy) {
  CliResult r = RunCli("fastest example1 --planner unoptimized --site deck");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'deck': no such accelerometer site"), std::string::npos) << r.output;
  r = RunCli("fastest example1 --planner unoptimized --base mounted");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("station.estimate=true"), std::string::npos) << r.output;
  r = RunCli("fastest example1 --planner unoptimized --limit peak_ug=-1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("peak_ug=X (X > 0"), std::string::npos) << r.output;
  r = RunCli("run example1 --set 'task.profile=\"time-scaled\"'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("needs a duration"), std::string::npos) << r.output;
}

// A limit no duration meets up to the longest probe: the search says so and what it saw.
TEST(FastestCliTest, ALimitNoDurationMeetsIsReported) {
  const fs::path out = FreshDir("basereact_fastest_", "none");
  const CliResult r = RunCli(
      "fastest example1 --planner unoptimized --limit peak_ug=1e-6 "
      "--max-factor 1.5 --out " +
      out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no compliant duration up to"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(out / "fastest.json");
  EXPECT_EQ(j["status"], "none");
  EXPECT_TRUE(j["fastest_s"].is_null());
  EXPECT_NEAR(j["last_noncompliant_s"].get<double>(), 1.5 * j["t_ref_s"].get<double>(), 1e-9);
}

// The baselines on the shipped examples: compliance is monotone in the duration over the
// probed range (a longer probe never fails where a shorter one passed), with the hard rack
// (the binding case: the rack's 25-Hz mode). A bench of searches, ~2 min on two cores; labelled
// `reproduce` (tests/CMakeLists.txt): the sanitized suite skips it.
TEST(FastestSweepTest, BaselinesAreMonotoneOnTheShippedExamples) {
  const fs::path out = FreshDir("basereact_fastest_", "sweep");
  const CliResult r = RunCli(
      "bench --fastest --planners unoptimized,pseudoinverse --bases station "
      "--set 'station.rack=\"hard\"' --tol 0.15 --check 3 --jobs 2 --out " +
      out.string());
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.output;
  int searches = 0;
  for (int e = 1; e <= 6; ++e) {
    for (const char* planner : {"unoptimized", "pseudoinverse"}) {
      const fs::path dir = out / "runs" / fmt::format("example{}-{}-station", e, planner);
      const nlohmann::json j = ReadJson(dir / "fastest.json");
      ASSERT_TRUE(j["monotone"].is_boolean()) << dir;
      EXPECT_TRUE(j["monotone"].get<bool>()) << dir << ": " << j["probes"].dump();
      EXPECT_GE(j["probes"].size(), 5u) << dir << ": at least two search probes and three checks";
      ++searches;
    }
  }
  EXPECT_EQ(searches, 12);
  std::ifstream md(out / "results.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| unoptimized |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("(1.00×)"), std::string::npos) << "unoptimized's own speed-up";
}

}  // namespace
}  // namespace basereact
