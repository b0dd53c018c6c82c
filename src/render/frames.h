// Image sequences of a run: a run-loop observer that renders the simulated state at a fixed
// frame rate into DIR/000000.png, 000001.png, ... (frame k shows t = k / fps), and the video
// made from them with ffmpeg when it is installed.
#ifndef BASEREACT_RENDER_FRAMES_H_
#define BASEREACT_RENDER_FRAMES_H_

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/offscreen.h"
#include "render/replay.h"
#include "sim/runner.h"

namespace basereact {

struct FrameOptions {
  double fps = 30;                // frames per simulated second
  int width = 640, height = 480;  // pixels
  CameraChoice camera;            // default: the model's first camera
  bool show_path = true;          // draw the desired end-effector path (dashed, with an arrow)
};

// Parses "WxH" (e.g. "640x480"). Throws InputError naming `text` when malformed or not positive.
void ParseImageSize(const std::string& text, int* width, int* height);

// Renders every sample at or after the next frame time (t >= k / fps - dt / 2). PNG encoding
// runs on a second thread, overlapping the simulation and the next render; at most a few frames
// are queued. Frames already in `dir` (NNNNNN.png) are removed at the start, so the directory
// holds exactly this run's frames. The observer reads the simulated state only.
class FrameRecorder : public RunObserver {
 public:
  FrameRecorder(std::filesystem::path dir, FrameOptions options);
  ~FrameRecorder() override;
  void OnStart(const RunInfo& info) override;
  void OnSample(const Sample& sample) override;
  void OnFinish(const RunResult& result) override;

  int frames() const { return frames_; }
  // Why writing a frame failed (e.g. a full disk), or empty. A failure while the run goes on
  // ends the run (OnSample throws); one found at OnFinish is only recorded here.
  const std::string& error() const { return error_text_; }
  const std::string& camera_name() const { return camera_name_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void Enqueue(Image image);
  void Writer();
  void Stop();

  std::filesystem::path dir_;
  FrameOptions options_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::vector<Segment> path_;
  std::string camera_name_;
  double dt_ = 0;
  int frames_ = 0;
  // the PNG writer thread and its queue
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<int, Image>> queue_;
  bool done_ = false;
  std::exception_ptr error_;
  std::string error_text_;
};

// Renders the frames of a past run from its log (frame k: the row nearest t = k / fps) into
// `dir` (stale NNNNNN.png removed first). Returns the number of frames. The log's rows must be
// at least as dense as the frames for a smooth sequence (log_every = 1 is).
int RenderFramesFromLog(const RunReplay& run, const FrameOptions& options,
                        const std::filesystem::path& dir);

// The outcome of MakeVideo.
struct VideoResult {
  bool written = false;
  std::string message;  // what was written, or why not (ffmpeg missing, ffmpeg's error)
};

// Encodes the frames in `frames_dir` into `out` with ffmpeg (`program`, a path or a PATH
// name): H.264 in MP4 for a ".mp4" path, a palette GIF for ".gif". Not an error when ffmpeg is
// missing: the result says it was skipped. Throws InputError for another extension.
VideoResult MakeVideo(const std::filesystem::path& frames_dir, double fps,
                      const std::filesystem::path& out, const std::string& program = "ffmpeg");

}  // namespace basereact

#endif  // BASEREACT_RENDER_FRAMES_H_
