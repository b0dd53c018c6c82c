#include "app/visuals.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/model.h"
#include "render/frames.h"
#include "render/plot.h"
#include "render/station_plot.h"
#include "render/timelapse.h"
#include "settings/params.h"
#include "sys/errors.h"

namespace basereact {

namespace {

// Whether run directory `dir` is a station run (its summary has "station").
bool HasStation(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return !j.is_discarded() && j.contains("station");
}

}  // namespace
namespace fs = std::filesystem;

namespace {

FrameOptions ToFrameOptions(const VisualArgs& args) {
  FrameOptions o;
  o.fps = args.fps;
  ParseImageSize(args.size, &o.width, &o.height);
  o.camera.name = args.camera;
  return o;
}

}  // namespace

void AddVisualOptions(CLI::App* app, VisualArgs* args) {
  app->add_flag(
      "--frames", args->frames,
      "write DIR/frames/NNNNNN.png (offscreen, OSMesa), and DIR/video.mp4 if ffmpeg is installed");
  app->add_option("--fps", args->fps, "frames per simulated second")->capture_default_str();
  app->add_option("--size", args->size, "frame size WxH (pixels)")->capture_default_str();
  app->add_option("--camera", args->camera,
                  "a camera of the model, or 'free' (default: the model's first camera)");
  app->add_option("--video", args->video, "video from the frames: mp4 | gif | none (needs ffmpeg)")
      ->capture_default_str();
  app->add_flag(
      "--timelapse", args->timelapse,
      "write DIR/timelapse.png: poses over the maneuver, earlier fainter, the desired path dashed");
  app->add_option("--poses", args->poses, "poses in the time-lapse")->capture_default_str();
  app->add_option("--timelapse-size", args->timelapse_size, "time-lapse size WxH (pixels)")
      ->capture_default_str();
  app->add_flag("--plots", args->plots,
                "write DIR/plots/{cost,reaction,ee_accel}.{png,svg} (gnuplot)");
}

void ValidateVisualArgs(const VisualArgs& args) {
  int w = 0, h = 0;
  ParseImageSize(args.size, &w, &h);
  ParseImageSize(args.timelapse_size, &w, &h);
  if (!(args.fps > 0) || !std::isfinite(args.fps)) {
    throw InputError(fmt::format("--fps must be positive, got {}", args.fps));
  }
  if (args.video != "mp4" && args.video != "gif" && args.video != "none") {
    throw InputError("--video must be mp4, gif or none, got '" + args.video + "'");
  }
  if (args.poses < 1) throw InputError(fmt::format("--poses must be >= 1, got {}", args.poses));
}

void CheckCamera(const VisualArgs& args, const fs::path& model) {
  if (args.camera.empty() || (!args.frames && !args.timelapse)) return;
  ModelPtr m = LoadModel(model);
  std::vector<std::string> names = CameraNames(m.get());
  if (std::find(names.begin(), names.end(), args.camera) == names.end()) {
    throw InputError(fmt::format("unknown camera '{}' (the model {} has: {})", args.camera,
                                 model.filename().string(), fmt::join(names, ", ")));
  }
}

std::unique_ptr<FrameRecorder> MakeFrameObserver(const VisualArgs& args, const fs::path& dir) {
  if (!args.frames) return nullptr;
  return std::make_unique<FrameRecorder>(dir / "frames", ToFrameOptions(args));
}

void WriteVisuals(const VisualArgs& args, const fs::path& dir, bool frames_rendered) {
  std::ostringstream silent;
  std::ostream& out = args.quiet ? silent : std::cout;
  if (args.frames) {
    if (!frames_rendered) {
      int n = RenderFramesFromLog(RunReplay::Load(dir), ToFrameOptions(args), dir / "frames");
      out << fmt::format("frames: {} ({} images)\n", (dir / "frames").string(), n);
    } else {
      out << "frames: " << (dir / "frames").string() << "\n";
    }
    if (args.video != "none") {
      VideoResult video = MakeVideo(dir / "frames", args.fps, dir / ("video." + args.video));
      out << video.message << "\n";
    }
  }
  if (args.timelapse) {
    TimelapseOptions o;
    o.poses = args.poses;
    ParseImageSize(args.timelapse_size, &o.width, &o.height);
    o.camera.name = args.camera;
    WritePng(dir / "timelapse.png", RenderTimelapse(RunReplay::Load(dir), o),
             PngCompression::kSmall);
    out << "time-lapse: " << (dir / "timelapse.png").string() << "\n";
  }
  if (args.plots) {
    PlotOptions o;
    o.out = dir / "plots";
    std::vector<fs::path> files = WritePlots({PlotRun{dir, ""}}, o);
    if (HasStation(dir)) {  // station base: spectra, accelerations, settling per site
      const std::vector<fs::path> station = WriteStationPlots(dir, o);
      files.insert(files.end(), station.begin(), station.end());
    }
    out << "plots: " << o.out.string() << " (" << files.size() << " files)\n";
  }
}

int PlotCommand(const PlotArgs& args) {
  if (args.runs.empty()) throw InputError("plot: give at least one run directory");
  if (!args.labels.empty() && args.labels.size() != args.runs.size()) {
    throw InputError(
        fmt::format("plot: {} labels for {} runs", args.labels.size(), args.runs.size()));
  }
  std::vector<PlotRun> runs;
  for (size_t i = 0; i < args.runs.size(); ++i) {
    runs.push_back(PlotRun{args.runs[i], args.labels.empty() ? "" : args.labels[i]});
  }
  PlotOptions o;
  o.out = args.out.empty() ? fs::path(args.runs[0]) / "plots" : fs::path(args.out);
  o.formats = SplitList(args.formats);
  ParseImageSize(args.size, &o.width, &o.height);
  o.title = args.title;
  o.log_cost = args.log_cost;
  std::vector<fs::path> files = WritePlots(runs, o);
  if (runs.size() == 1 && HasStation(runs[0].dir)) {
    const std::vector<fs::path> station = WriteStationPlots(runs[0].dir, o);
    files.insert(files.end(), station.begin(), station.end());
  }
  for (const fs::path& f : files) std::cout << f.string() << "\n";
  return 0;
}

}  // namespace basereact
