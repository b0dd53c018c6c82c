// The command line's pictures: `basereact render RUN_DIR` (time-lapse, frames, video from a
// finished run), `basereact plot RUN_DIR...` (figures), and the same as options of `run`.
#ifndef BASEREACT_APP_VISUALS_H_
#define BASEREACT_APP_VISUALS_H_

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "render/frames.h"
#include "sim/runner.h"

namespace basereact {

// What to draw, shared by `run` and `render`.
struct VisualArgs {
  bool frames = false;  // DIR/frames/NNNNNN.png
  double fps = 30;
  std::string size = "640x480";
  std::string camera;         // empty: the model's first camera
  std::string video = "mp4";  // mp4 | gif | none: DIR/video.<ext> from the frames (needs ffmpeg)
  bool timelapse = false;     // DIR/timelapse.png
  int poses = 8;
  std::string timelapse_size = "1200x900";
  bool plots = false;  // DIR/plots/{cost,reaction,ee_accel}.{png,svg}
  bool quiet = false;  // print nothing but errors (run --quiet)
};

// Adds the VisualArgs options to a subcommand.
void AddVisualOptions(CLI::App* app, VisualArgs* args);

// Checks the options before anything runs (sizes, fps, video format, poses); throws InputError.
void ValidateVisualArgs(const VisualArgs& args);

// Checks that --camera names a camera of the MJCF `model` (before a run starts); throws
// InputError listing the cameras it has.
void CheckCamera(const VisualArgs& args, const std::filesystem::path& model);

// `run --frames`: the observer that records frames during the run into DIR/frames; null when
// no frames are asked for.
std::unique_ptr<FrameRecorder> MakeFrameObserver(const VisualArgs& args,
                                                 const std::filesystem::path& dir);

// After a run (or for `render`): the video from DIR/frames, the time-lapse and the plots, as
// asked; prints what was written. `frames_rendered` is false when `render` must still draw the
// frames from the log.
void WriteVisuals(const VisualArgs& args, const std::filesystem::path& dir, bool frames_rendered);

// `basereact plot RUN_DIR... --out DIR`: figures of one or several runs overlaid.
struct PlotArgs {
  std::vector<std::string> runs;
  std::string out;                  // default: the first run's DIR/plots
  std::vector<std::string> labels;  // one per run; default from each summary.json
  std::string formats = "png,svg";
  std::string size = "900x600";
  std::string title;
  bool log_cost = false;
};
int PlotCommand(const PlotArgs& args);

}  // namespace basereact

#endif  // BASEREACT_APP_VISUALS_H_
