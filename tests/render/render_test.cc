// Offscreen rendering (OSMesa): every model renders headless, shows its arm where the camera's
// projection puts it, renders identically twice; frames, replayed frames, time-lapse figures
// and videos.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "assembly/run_scenario.h"
#include "io/scenario.h"
#include "model/model.h"
#include "render/frames.h"
#include "render/offscreen.h"
#include "render/timelapse.h"
#include "sys/errors.h"
#include "sys/process.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("basereact_render_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Pixels that differ from the image's most common colour (the background).
double ForegroundFraction(const Image& image) {
  std::map<std::array<std::uint8_t, 3>, long> counts;
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    ++counts[{image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]}];
  }
  long most = 0;
  for (const auto& [colour, n] : counts) most = std::max(most, n);
  return 1.0 - static_cast<double>(most) / (image.width * image.height);
}

size_t DistinctColours(const Image& image) {
  std::set<std::array<std::uint8_t, 3>> colours;
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    colours.insert({image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]});
  }
  return colours.size();
}

// The geom id seen at the pixel of `p`, or within one pixel of it (a capsule's axis may fall on
// a pixel edge); -2 when `p` projects outside the image.
int GeomAt(const SceneRenderer& r, const std::vector<int>& ids, const Eigen::Vector3d& p,
           int want) {
  PixelPoint px = r.Project(p);
  if (!px.visible) return -2;
  int seen = -1;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      int x = std::clamp(static_cast<int>(px.x) + dx, 0, r.width() - 1);
      int y = std::clamp(static_cast<int>(px.y) + dy, 0, r.height() - 1);
      int id = ids[static_cast<size_t>(y) * r.width() + x];
      if (id == want) return id;
      if (dx == 0 && dy == 0) seen = id;
    }
  }
  return seen;
}

std::vector<fs::path> AllModels() {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(SourcePath("models"))) {
    if (e.path().extension() == ".xml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class ModelRenderTest : public MujocoTest, public ::testing::WithParamInterface<fs::path> {};

// Each model at a bent pose (every arm joint at 0.4 rad), default camera: the image is not blank,
// at the projection of every arm link's midpoint the segmentation render shows that link, the
// end effector is in the frame, and rendering again (also by a second renderer) gives the same
// bytes.
TEST_P(ModelRenderTest, ArmAppearsWhereProjected) {
  ModelPtr m = LoadModel(GetParam());
  DataPtr d = MakeData(m.get());
  const int link1 = mj_name2id(m.get(), mjOBJ_BODY, "link1");
  ASSERT_GE(link1, 0);
  for (int j = 0; j < m->njnt; ++j) {
    const std::string name = ObjectName(m.get(), mjOBJ_JOINT, j);
    if (name.size() >= 2 && name[0] == 'j' && std::isdigit(name[1]))
      d->qpos[m->jnt_qposadr[j]] = 0.4;
  }
  mj_forward(m.get(), d.get());

  SceneRenderer r(m.get(), 320, 240);
  EXPECT_EQ(r.camera_name(), m->ncam > 0 ? ObjectName(m.get(), mjOBJ_CAMERA, 0) : "free");
  Image image = r.Render(d.get());
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  EXPECT_GT(ForegroundFraction(image), 0.005) << "blank image";
  EXPECT_GT(DistinctColours(image), 20u);

  std::vector<int> ids = r.GeomIds(d.get());
  int checked = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = ObjectName(m.get(), mjOBJ_GEOM, g);
    if (name.rfind("link", 0) != 0) continue;  // the arm's links: link<i>_geom
    Eigen::Vector3d mid(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    EXPECT_EQ(GeomAt(r, ids, mid, g), g) << name << " is not where its projection says";
    // the colour render shows something there too
    PixelPoint px = r.Project(mid);
    if (!px.visible) continue;  // reported by the check above
    const std::uint8_t* c = image.at(static_cast<int>(px.x), static_cast<int>(px.y));
    EXPECT_FALSE(c[0] < 70 && c[1] < 80 && c[2] < 90 && std::abs(c[0] - c[2]) < 40)
        << name << ": the colour image shows the floor at the link's pixel";
    ++checked;
  }
  EXPECT_GE(checked, 3);
  const int ee = mj_name2id(m.get(), mjOBJ_SITE, "ee");
  ASSERT_GE(ee, 0);
  EXPECT_TRUE(r.Project(Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ee)).visible)
      << "the camera does not frame the end effector";

  // the same state rendered again, and by a second renderer, gives the same bytes
  EXPECT_EQ(r.Render(d.get()).rgb, image.rgb);
  SceneRenderer other(m.get(), 320, 240);
  EXPECT_EQ(other.Render(d.get()).rgb, image.rgb);
}

INSTANTIATE_TEST_SUITE_P(AllModels, ModelRenderTest, ::testing::ValuesIn(AllModels()),
                         [](const ::testing::TestParamInfo<fs::path>& info) {
                           return info.param.stem().string();
                         });

class RenderTest : public MujocoTest {};

TEST_F(RenderTest, RejectsUnknownCameraAndBadSize) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  EXPECT_THROW(SceneRenderer(m.get(), 64, 48, CameraChoice{"nope"}), InputError);
  EXPECT_THROW(SceneRenderer(m.get(), 0, 48), InputError);
  EXPECT_EQ(CameraNames(m.get()), (std::vector<std::string>{"top", "oblique", "free"}));
  int w = 0, h = 0;
  ParseImageSize("640x480", &w, &h);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  for (const char* bad : {"640", "0x480", "640x", "axb", "-1x2"}) {
    EXPECT_THROW(ParseImageSize(bad, &w, &h), InputError) << bad;
  }
}

// A size larger than the model's offscreen buffer is rendered whole, not cropped.
TEST_F(RenderTest, LargerThanOffscreenBuffer) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  ASSERT_LT(m->vis.global.offheight, 1000);
  DataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());
  SceneRenderer r(m.get(), 300, 1000);
  Image image = r.Render(d.get());
  // the floor fills the frame: neither the top nor the bottom row is black (a cropped part,
  // beyond the buffer, would be)
  long dark = 0;
  for (int x = 0; x < image.width; ++x) {
    for (int y : {0, image.height - 1}) {
      const std::uint8_t* c = image.at(x, y);
      dark += c[0] + c[1] + c[2] == 0;
    }
  }
  EXPECT_EQ(dark, 0);
}

// Frames recorded during a run: one per 1/fps of simulated time, the arm moving; rendering the
// same frames later from the run's log gives identical images.
TEST_F(RenderTest, FramesDuringRunMatchFramesFromLog) {
  fs::path dir = TempDir("frames");
  Scenario s = LoadScenario("example1", {"planner=unoptimized"});
  FrameOptions o;
  o.fps = 20;
  o.width = 160;
  o.height = 120;
  o.show_path = false;  // the run samples the path from the planner, the replay from the log
  FrameRecorder recorder(dir / "frames", o);
  // a stale frame from an earlier run is removed
  fs::create_directories(dir / "frames");
  WritePng(dir / "frames" / "999999.png", Image{1, 1, {0, 0, 0}});
  RunOutcome outcome = RunScenario(s, dir / "run", {&recorder});
  ASSERT_TRUE(outcome.ok) << outcome.reason;
  RunReplay replay = RunReplay::Load(dir / "run");
  const double last_t = replay.log().rows.back()[0];
  const int expected = static_cast<int>(std::floor(last_t * o.fps + 1e-9)) + 1;
  EXPECT_EQ(recorder.frames(), expected) << "last t " << last_t;
  EXPECT_FALSE(fs::exists(dir / "frames" / "999999.png"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    files += e.path().extension() == ".png";
  EXPECT_EQ(files, expected);
  Image first = ReadPng(dir / "frames" / "000000.png");
  Image middle = ReadPng(dir / "frames" / fmt::format("{:06d}.png", expected / 2));
  EXPECT_EQ(first.width, 160);
  EXPECT_NE(first.rgb, middle.rgb) << "the arm does not move in the frames";

  const int replayed = RenderFramesFromLog(replay, o, dir / "replayed");
  ASSERT_EQ(replayed, expected);
  for (int k = 0; k < expected; ++k) {
    std::string name = fmt::format("{:06d}.png", k);
    EXPECT_EQ(ReadPng(dir / "frames" / name).rgb, ReadPng(dir / "replayed" / name).rgb) << name;
  }
}

// Time-lapse figure of example 2: white background, several poses, reproducible; on the
// device and counter-arm models every moving part is visible in it.
TEST_F(RenderTest, TimelapseOfExample2) {
  fs::path dir = TempDir("timelapse");
  ASSERT_TRUE(RunScenario(LoadScenario("example2", {"planner=unoptimized"}), dir).ok);
  RunReplay run = RunReplay::Load(dir);
  TimelapseOptions o;
  o.width = 400;
  o.height = 300;
  o.poses = 5;
  std::vector<double> times;
  Image image = RenderTimelapse(run, o, &times);
  ASSERT_EQ(times.size(), 5u);
  EXPECT_DOUBLE_EQ(times.front(), 0);
  EXPECT_NEAR(times.back(), run.maneuver_time(), 1e-12);
  // white background, a drawing on it
  const std::uint8_t* corner = image.at(0, 0);
  EXPECT_EQ(corner[0] + corner[1] + corner[2], 3 * 255);
  EXPECT_GT(ForegroundFraction(image), 0.02);
  EXPECT_EQ(RenderTimelapse(run, o).rgb, image.rgb) << "not reproducible";
  o.poses = 1;
  EXPECT_NE(RenderTimelapse(run, o).rgb, image.rgb);
  // the dashed path is drawn: there are near-black pixels (the arm's colours are not)
  long black = 0;
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    black += image.rgb[i] < 40 && image.rgb[i + 1] < 40 && image.rgb[i + 2] < 40;
  }
  EXPECT_GT(black, 20);
  o.poses = 0;
  EXPECT_THROW(RenderTimelapse(run, o), InputError);
}

struct MovingPartsCase {
  std::string scenario, planner, base;
};
void PrintTo(const MovingPartsCase& c, std::ostream* os) {
  *os << c.scenario << " " << c.planner << " " << c.base;
}

class TimelapseMovingPartsTest : public MujocoTest,
                                 public ::testing::WithParamInterface<MovingPartsCase> {};

TEST_P(TimelapseMovingPartsTest, EveryMovingGeomVisible) {
  const MovingPartsCase& c = GetParam();
  fs::path dir = TempDir("parts_" + c.scenario + c.planner + c.base);
  ASSERT_TRUE(
      RunScenario(LoadScenario(c.scenario, {"planner=" + c.planner, "base=" + c.base}), dir).ok);
  RunReplay run = RunReplay::Load(dir);
  TimelapseOptions o;
  o.width = 800;
  o.height = 600;
  o.poses = 4;
  SceneRenderer renderer(run.model(), o.width, o.height, o.camera);
  ComposeTimelapse(run, o, &renderer);
  std::vector<int> ids = renderer.SceneGeomIds();
  std::map<int, long> pixels;
  for (int id : ids) {
    if (id >= 0) ++pixels[id];
  }
  const mjModel* m = run.model();
  const int base = mj_name2id(m, mjOBJ_BODY, "base");
  // the devices (wheels, proof masses: leaf bodies on the base) sit inside the translucent base
  // box, where the segmentation reports the box or a neighbour; the arm and a counter-arm are
  // outside it
  auto inside_base = [&](int body) {
    if (body == base) return true;
    if (m->body_parentid[body] != base) return false;
    for (int b = 0; b < m->nbody; ++b) {
      if (b != body && m->body_parentid[b] == body) return false;
    }
    return true;
  };
  int moving = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_weldid[m->geom_bodyid[g]] == 0) continue;  // static
    if (inside_base(m->geom_bodyid[g])) continue;
    ++moving;
    EXPECT_GT(pixels[g], 0) << ObjectName(m, mjOBJ_GEOM, g) << " is not visible in the time-lapse";
  }
  EXPECT_GE(moving, 3);
}

INSTANTIATE_TEST_SUITE_P(Compensated, TimelapseMovingPartsTest,
                         ::testing::Values(MovingPartsCase{"example1", "base-actuators", "mounted"},
                                           MovingPartsCase{"example6", "base-actuators",
                                                           "floating"},
                                           MovingPartsCase{"example2", "balancing-arm", "mounted"},
                                           MovingPartsCase{"example6", "balancing-arm", "mounted"}),
                         [](const ::testing::TestParamInfo<MovingPartsCase>& info) {
                           std::string name = info.param.scenario + "_" + info.param.planner + "_" +
                                              info.param.base;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// Above the tick rate (2000 frames/s at 1 ms) frame k still shows t = k / fps: samples repeat.
TEST_F(RenderTest, FramesAboveTheTickRate) {
  fs::path dir = TempDir("fast_frames");
  FrameOptions o;
  o.fps = 2000;
  o.width = 32;
  o.height = 24;
  o.show_path = false;
  FrameRecorder recorder(dir / "frames", o);
  RunOutcome outcome =
      RunScenario(LoadScenario("example1", {"planner=unoptimized"}), dir / "run", {&recorder});
  ASSERT_TRUE(outcome.ok) << outcome.reason;
  const double last_t = RunReplay::Load(dir / "run").log().rows.back()[0];
  EXPECT_EQ(recorder.frames(), static_cast<int>(std::floor(last_t * o.fps + 0.5 + 1e-9)) + 1);
}

TEST_F(RenderTest, VideoSkippedWithoutFfmpeg) {
  fs::path dir = TempDir("video_skip");
  VideoResult v = MakeVideo(dir, 10, dir / "video.mp4", "/nonexistent/ffmpeg");
  EXPECT_FALSE(v.written);
  EXPECT_NE(v.message.find("not installed"), std::string::npos) << v.message;
  EXPECT_FALSE(fs::exists(dir / "video.mp4"));
  EXPECT_THROW(MakeVideo(dir, 10, dir / "video.avi"), InputError);
}

TEST_F(RenderTest, VideoWithFfmpeg) {
  if (!ProgramAvailable("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed (optional)";
  fs::path dir = TempDir("video");
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  DataPtr d = MakeData(m.get());
  SceneRenderer r(m.get(), 96, 64);
  for (int k = 0; k < 5; ++k) {
    d->qpos[0] = 0.2 * k;
    mj_forward(m.get(), d.get());
    WritePng(dir / fmt::format("{:06d}.png", k), r.Render(d.get()));
  }
  for (const char* name : {"video.mp4", "video.gif"}) {
    VideoResult v = MakeVideo(dir, 10, dir / name);
    EXPECT_TRUE(v.written) << v.message;
    EXPECT_GT(fs::file_size(dir / name), 500u) << name;
  }
}

TEST_F(RenderTest, ReplayRejectsWhatIsNotARunDirectory) {
  fs::path dir = TempDir("not_a_run");
  try {
    RunReplay::Load(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace basereact
