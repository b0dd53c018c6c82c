// The station base (station/station.h, station/station_monitor.h): the composed model, the rigid
// station it must reduce to with a stiff interface, the run's accelerations and requirement
// report, bad input.
#include "station/station.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/arm.h"
#include "model/model.h"
#include "sim/runner.h"
#include "station/microgravity_limits.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

class StationTest : public MujocoTest {};

TEST_F(StationTest, TheComposedModelHangsTheArmFromTheStation) {
  StationSettings s;
  s.rack = "hard";
  s.rack_frequency_hz = 20;
  s.rack_damping_ratio = 0.1;
  ModelPtr m = LoadModelFromString(StationModelXml(SourcePath("models/planar3_mounted.xml"), s));
  const ArmIndex arm = IndexArm(m.get());
  EXPECT_TRUE(arm.station());
  EXPECT_FALSE(arm.floating);
  EXPECT_EQ(arm.n(), 3);
  EXPECT_EQ(arm.support_dofs.size(), 12u);  // the station's 6, the rack's 6
  const int station = mj_name2id(m.get(), mjOBJ_BODY, "station");
  const int rack = mj_name2id(m.get(), mjOBJ_BODY, "rack");
  ASSERT_GE(rack, 0);
  EXPECT_EQ(m->body_parentid[rack], station);
  EXPECT_EQ(m->body_parentid[arm.base_body], rack);
  EXPECT_DOUBLE_EQ(m->body_mass[station], 420000);
  // k = m (2 pi f)^2 with m the rack and the arm it carries (3 links of 1 kg)
  const int x = mj_name2id(m.get(), mjOBJ_JOINT, "rack_x");
  const double w = 2 * M_PI * 20;
  EXPECT_NEAR(m->jnt_stiffness[x], 503 * w * w, 1e-6 * 503 * w * w);
  EXPECT_NEAR(m->dof_damping[m->jnt_dofadr[x]], 2 * 0.1 * 503 * w, 1e-9 * 503 * w);
  const std::vector<StationAccelerometer> acc = StationAccelerometers(m.get());
  ASSERT_EQ(acc.size(), 2u);
  EXPECT_EQ(acc[0].site, "near");
  EXPECT_EQ(acc[1].site, "lab");
  EXPECT_EQ(m->site_bodyid[mj_name2id(m.get(), mjOBJ_SITE, "near")], rack);
  EXPECT_EQ(m->site_bodyid[mj_name2id(m.get(), mjOBJ_SITE, "lab")], station);
}

// Records the mount wrench and the sites' accelerations at every tick.
class Recorder : public RunObserver {
 public:
  explicit Recorder(const mjModel* m) : acc_(StationAccelerometers(m)) {}
  void OnSample(const Sample& s) override {
    force.push_back(s.reaction.force);
    moment.push_back(s.reaction.moment);
    std::vector<Eigen::Vector3d> a;
    for (const StationAccelerometer& x : acc_) a.emplace_back(s.data->sensordata + x.adr);
    accel.push_back(a);
  }
  std::vector<Eigen::Vector3d> force, moment;
  std::vector<std::vector<Eigen::Vector3d>> accel;

 private:
  std::vector<StationAccelerometer> acc_;
};

double Rms(const std::vector<Eigen::Vector3d>& v) {
  double sum = 0;
  for (const Eigen::Vector3d& x : v) sum += x.squaredNorm();
  return std::sqrt(sum / static_cast<double>(v.size()));
}

// With a stiff interface (25 Hz, the hard rack's) the simulated station's site accelerations are
// those of one rigid body - station and rack - pushed by the arm's measured reaction: RMS within
// 1% of RigidStationAccelerations at the sites on the station, on every example, for the
// baselines. A site on the rack itself is not: the claim fails there (see below). The rigid body:
// mass M + m_rack, CoM c between theirs, inertia about c by the parallel-axis theorem; the arm
// pushes it with the base reaction (minus what support exerts on the arm), moved from the mount to
// c.
TEST_F(StationTest, AStiffInterfaceIsTheRigidStation) {
  for (const char* example :
       {"example1", "example2", "example3", "example4", "example5", "example6"}) {
    for (const char* planner : {"unoptimized", "pseudoinverse"}) {
      for (const char* rack_kind : {"none", "hard"}) {
        SCOPED_TRACE(std::string(example) + " " + planner + " rack " + rack_kind);
        auto run =
            PrepareRun(LoadScenario(example, {"base=station", std::string("planner=") + planner,
                                              "station.rack=\"" + std::string(rack_kind) + "\""}));
        const mjModel* m = run->model.get();
        Recorder rec(m);
        ASSERT_TRUE(basereact::Run(run->setup, *run->planner, {&rec}).ok);
        DataPtr d = MakeData(m);
        mj_forward(m, d.get());  // the initial pose: where the mount and the sites are
        const Eigen::Vector3d mount(d->site_xpos + 3 * run->arm.mount_site);
        const int station = run->arm.station_body, rack = mj_name2id(m, mjOBJ_BODY, "rack");
        const Eigen::Vector3d cs(d->xipos + 3 * station);
        const Eigen::Vector3d cr = rack >= 0 ? Eigen::Vector3d(d->xipos + 3 * rack) : cs;
        const double ms = m->body_mass[station], mr = rack >= 0 ? m->body_mass[rack] : 0;
        RigidStation rigid;
        rigid.mass = ms + mr;
        const Eigen::Vector3d c = (ms * cs + mr * cr) / rigid.mass;
        auto parallel = [](double mass, const Eigen::Vector3d& r) {
          return mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
        };
        rigid.inertia = Eigen::Vector3d(m->body_inertia + 3 * station).asDiagonal();
        if (rack >= 0) {
          rigid.inertia +=
              Eigen::Matrix3d(Eigen::Vector3d(m->body_inertia + 3 * rack).asDiagonal());
        }
        rigid.inertia += parallel(ms, cs - c) + parallel(mr, cr - c);
        const size_t n = rec.force.size();
        Eigen::MatrixX3d f(n, 3), tau(n, 3);
        for (size_t i = 0; i < n; ++i) {
          const Eigen::Vector3d push = rec.force[i];  // the base reaction: the robot on the station
          f.row(i) = push.transpose();
          tau.row(i) = (rec.moment[i] + (mount - c).cross(push)).transpose();
        }
        const std::vector<StationAccelerometer> acc = StationAccelerometers(m);
        for (size_t k = 0; k < acc.size(); ++k) {
          const Eigen::Vector3d site(d->site_xpos +
                                     3 * mj_name2id(m, mjOBJ_SITE, acc[k].site.c_str()));
          const Eigen::MatrixX3d expected = RigidStationAccelerations(rigid, f, tau, site - c);
          std::vector<Eigen::Vector3d> simulated, formula;
          for (size_t i = 0; i < n; ++i) {
            simulated.push_back(rec.accel[i][k]);
            formula.push_back(expected.row(static_cast<Eigen::Index>(i)).transpose());
          }
          const double ratio = Rms(simulated) / Rms(formula);
          if (m->site_bodyid[mj_name2id(m, mjOBJ_SITE, acc[k].site.c_str())] == station) {
            EXPECT_NEAR(ratio, 1, 0.01) << acc[k].site;
          } else {
            // on the rack itself its own deflection x = F / k adds F'' / k, which the rigid body
            // has not: measured 4-23x the rigid RMS at 25-50 Hz (docs/microgravity.md)
            EXPECT_GT(ratio, 1.5) << acc[k].site;
          }
        }
      }
    }
  }
}

// A station run: its log's accelerometer columns in µg, its summary's requirement report.
TEST_F(StationTest, ARunReportsTheRequirementsPerSite) {
  const fs::path dir = FreshDir("basereact_station_test_", "run");
  CliResult r = RunCli(
      "run example1 --planner unoptimized --base station --set sim.hold=100 "
      "--set 'station.rack=\"isolated\"' --quiet --out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir / "summary.json"));
  ASSERT_TRUE(j.contains("station"));
  const nlohmann::json& near = j["station"]["sites"]["near"];
  const nlohmann::json& lab = j["station"]["sites"]["lab"];
  EXPECT_EQ(near["body"], "rack");
  EXPECT_EQ(lab["body"], "station");
  // the isolated rack shakes with the arm; the station beyond it feels less than the rack
  EXPECT_GT(near["peak_ug"].get<double>(), 10 * lab["peak_ug"].get<double>());
  EXPECT_FALSE(near["bands"].empty());
  for (const nlohmann::json& b : near["bands"]) {
    EXPECT_NEAR(b["margin_db"].get<double>(),
                20 * std::log10(b["limit_ug"].get<double>() / b["rms_ug"].get<double>()), 1e-9);
  }
  const std::string log = ReadText(dir / "log.csv");
  const std::string header = log.substr(0, log.find('\n'));
  EXPECT_NE(header.find(",near_ax_ug,near_ay_ug,near_az_ug,lab_ax_ug,lab_ay_ug,lab_az_ug"),
            std::string::npos)
      << header;
  // the model that ran, saved, is the composed one
  EXPECT_NE(ReadText(dir / "model.xml").find("station_free"), std::string::npos);
}

// The mounted base's post-processed estimate: labelled so, and the same accelerations as the
// simulated station without a rack at the station's sites (the rigid formula holds there).
TEST_F(StationTest, TheMountedEstimateIsTheRigidStation) {
  const fs::path dir = FreshDir("basereact_station_test_", "estimate");
  const std::string common = "run example1 --planner unoptimized --set sim.hold=100 --quiet ";
  CliResult mounted = RunCli(common + "--set station.estimate=true --out " + (dir / "m").string());
  ASSERT_EQ(mounted.status, 0) << mounted.output;
  CliResult station = RunCli(common + "--base station --out " + (dir / "s").string());
  ASSERT_EQ(station.status, 0) << station.output;
  const nlohmann::json e = nlohmann::json::parse(ReadText(dir / "m" / "summary.json"));
  const nlohmann::json s = nlohmann::json::parse(ReadText(dir / "s" / "summary.json"));
  ASSERT_TRUE(e.contains("station_estimate"));
  EXPECT_FALSE(e.contains("station"));
  EXPECT_NE(e["station_estimate"]["source"].get<std::string>().find("post-processed"),
            std::string::npos);
  for (const char* site : {"near", "lab"}) {
    const double estimated = e["station_estimate"]["sites"][site]["rms_ug"];
    const double simulated = s["station"]["sites"][site]["rms_ug"];
    EXPECT_NEAR(estimated / simulated, 1, 0.01) << site;
  }
  // the mounted run's log is a mounted run's: no accelerometer columns
  EXPECT_EQ(ReadText(dir / "m" / "log.csv").find("_ax_ug"), std::string::npos);
}

// The station base as a new user types it: the hold fills the analysis interval by itself, the
// verdict is printed, and the hold (linear) adds a decimated tail to the log.
TEST_F(StationTest, RunsAsTypedWithItsVerdict) {
  const fs::path dir = FreshDir("basereact_station_test_", "typed");
  CliResult r = RunCli("run example1 --base station --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("station (1 x 100 s, the ISS limits): lab complies"), std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir / "summary.json"));
  EXPECT_EQ(j["hold"]["method"], "linear");
  EXPECT_GE(j["duration_s"].get<double>(), 100.0);
  // the log: every tick of the maneuver, then a row every 0.25 s of the hold, and the last
  const std::string log = ReadText(dir / "log.csv");
  const long rows = std::count(log.begin(), log.end(), '\n') - 1;
  const long maneuver_rows = std::lround(j["maneuver_time"].get<double>() / 0.001) + 1;
  EXPECT_NEAR(rows, maneuver_rows + 400, 2) << rows;
}

TEST_F(StationTest, BadStationInputIsRefused) {
  const fs::path dir = FreshDir("basereact_station_test_", "bad");
  struct Case {
    std::string sets, says;
  };
  const std::vector<Case> cases = {
      {"--set sim.hold=1", "shorter than the ISS vibratory requirement's 100-s analysis interval"},
      {"--set 'station.hold=\"fast\"'", "hold: linear or simulate"},
      {"--set sim.hold_log_every=-1", "'hold_log_every': must be >= 0"},
      {"--set sim.hold=100 --set 'station.sites.x={body=\"truss\"}'", "'truss' is no body"},
      {"--set sim.hold=100 --set 'station.sites.x={body=\"rack\"}'", "rack = \"none\""},
      {"--set sim.hold=100 --set station.mass_kg=-1", "mass_kg: must be > 0"},
      {"--set sim.hold=100 --set 'station.rack=\"hard\"' --set station.rack_frequency_hz=-5",
       "rack_frequency_hz: must be >= 0"},
      {"--set sim.hold=100 --set 'station.rack=\"hard\"' --set station.rack_damping_ratio=1.5",
       "rack_damping_ratio: must be in (0, 1]"},
      {"--set sim.hold=100 --set 'station.rack=\"floppy\"'", "none, hard or isolated"},
  };
  for (const Case& c : cases) {
    CliResult r =
        RunCli("run example1 --base station --quiet --out " + dir.string() + " " + c.sets);
    EXPECT_EQ(r.status, 2) << c.sets << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.sets << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
}  // namespace basereact
