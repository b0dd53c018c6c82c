#include "render/frames.h"

#include <fmt/format.h>

#include <cmath>
#include <regex>

#include "render/overlay.h"
#include "sys/errors.h"
#include "sys/interrupt.h"
#include "sys/process.h"

namespace basereact {
namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxQueued = 4;

// The desired path on the models' dark floor: light, thin dashes.
PathStyle FramePathStyle() {
  PathStyle style;
  for (int i = 0; i < 3; ++i) style.rgba[i] = 0.92f;
  return style;
}
const std::regex kFrameName("[0-9]{6}\\.png");

// Empties `dir` of frames (creating it), so it holds one run's sequence only.
void ClearFrames(const fs::path& dir) {
  fs::create_directories(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (std::regex_match(e.path().filename().string(), kFrameName)) fs::remove(e.path());
  }
}

fs::path FramePath(const fs::path& dir, int k) { return dir / fmt::format("{:06d}.png", k); }

}  // namespace

void ParseImageSize(const std::string& text, int* width, int* height) {
  std::smatch m;
  static const std::regex kSize("([0-9]{1,5})x([0-9]{1,5})");
  constexpr int kMaxSide = 8192;  // within llvmpipe's renderbuffer limit
  if (!std::regex_match(text, m, kSize) || std::stoi(m[1]) <= 0 || std::stoi(m[2]) <= 0 ||
      std::stoi(m[1]) > kMaxSide || std::stoi(m[2]) > kMaxSide) {
    throw InputError("image size '" + text + "': expected WIDTHxHEIGHT in pixels, each 1.." +
                     std::to_string(kMaxSide) + ", e.g. 640x480");
  }
  *width = std::stoi(m[1]);
  *height = std::stoi(m[2]);
}

FrameRecorder::FrameRecorder(fs::path dir, FrameOptions options)
    : dir_(std::move(dir)), options_(std::move(options)) {
  if (!(options_.fps > 0) || !std::isfinite(options_.fps)) {
    throw InputError(fmt::format("frame rate must be positive, got {}", options_.fps));
  }
}

FrameRecorder::~FrameRecorder() { Stop(); }

void FrameRecorder::OnStart(const RunInfo& info) {
  const RunSetup& setup = *info.setup;
  renderer_ = std::make_unique<SceneRenderer>(setup.model, options_.width, options_.height,
                                              options_.camera);
  camera_name_ = renderer_->camera_name();
  dt_ = setup.model->opt.timestep;
  // the desired path, sampled every 10 ms
  path_.clear();
  if (options_.show_path && setup.planner.path) {
    const CartesianPath& path = *setup.planner.path;
    std::vector<Eigen::Vector3d> points;
    const int n = std::max(2, static_cast<int>(std::ceil(path.duration() / 0.01)));
    for (int i = 0; i <= n; ++i) points.push_back(path.Evaluate(path.duration() * i / n).p);
    path_ = DashedPath(points, FramePathStyle());
  }
  ClearFrames(dir_);
  frames_ = 0;
  done_ = false;
  error_ = nullptr;
  writer_ = std::thread(&FrameRecorder::Writer, this);
}

void FrameRecorder::OnSample(const Sample& sample) {
  if (sample.t < frames_ / options_.fps - 0.5 * dt_) return;
  Image image = renderer_->Render(sample.data, path_);
  // every frame time up to this sample shows it (several when fps > 1 / dt)
  while (sample.t + 0.5 * dt_ > (frames_ + 1) / options_.fps) Enqueue(image);
  Enqueue(std::move(image));
}

void FrameRecorder::Enqueue(Image image) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(frames_++, std::move(image));
  changed_.notify_all();
}

void FrameRecorder::Writer() {
  for (;;) {
    std::pair<int, Image> item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || done_; });
      if (queue_.empty()) return;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      WritePng(FramePath(dir_, item.first), item.second, PngCompression::kFast);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
      changed_.notify_all();
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    changed_.notify_all();
  }
}

void FrameRecorder::Stop() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    changed_.notify_all();
  }
  writer_.join();
}

void FrameRecorder::OnFinish(const RunResult& /*result*/) {
  Stop();  // every queued frame is on disk
  if (!error_) return;
  try {
    std::rethrow_exception(error_);
  } catch (const std::exception& e) {
    error_text_ = e.what();
  }
}

int RenderFramesFromLog(const RunReplay& run, const FrameOptions& options, const fs::path& dir) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) {
    throw InputError(fmt::format("frame rate must be positive, got {}", options.fps));
  }
  SceneRenderer renderer(run.model(), options.width, options.height, options.camera);
  std::vector<Segment> path;
  if (options.show_path) path = DashedPath(run.DesiredPath(), FramePathStyle());
  ClearFrames(dir);
  DataPtr state = MakeData(run.model());
  const double end = run.log().rows.back()[0];
  int k = 0;
  for (; k / options.fps <= end + 1e-9; ++k) {
    ThrowIfStopped();  // a stop request ends the rendering (interrupt.h)
    run.SetState(run.RowAt(k / options.fps), state.get());
    WritePng(FramePath(dir, k), renderer.Render(state.get(), path), PngCompression::kFast);
  }
  return k;
}

VideoResult MakeVideo(const fs::path& frames_dir, double fps, const fs::path& out,
                      const std::string& program) {
  VideoResult result;
  const std::string ext = out.extension().string();
  if (ext != ".mp4" && ext != ".gif") {
    throw InputError("video '" + out.string() + "': the extension must be .mp4 or .gif");
  }
  if (!ProgramAvailable(program)) {
    result.message = "video skipped: " + program + " is not installed (apt-get install ffmpeg)";
    return result;
  }
  std::vector<std::string> argv = {program,      "-y",
                                   "-loglevel",  "error",
                                   "-framerate", fmt::format("{}", fps),
                                   "-i",         (frames_dir / "%06d.png").string()};
  if (ext == ".mp4") {
    // H.264 needs even sizes; yuv420p plays everywhere
    for (const char* a : {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt",
                          "yuv420p", "-movflags", "+faststart"}) {
      argv.push_back(a);
    }
  } else {
    argv.push_back("-vf");
    argv.push_back("split[a][b];[a]palettegen[p];[b][p]paletteuse");
  }
  argv.push_back(out.string());
  ProgramResult run = RunProgram(argv, 0, [] { return StopSignal() != 0; });
  ThrowIfStopped();
  if (!run.ok()) {
    result.message =
        fmt::format("video failed: {} exited with {}: {}", program, run.exit_code, run.output);
    return result;
  }
  result.written = true;
  result.message = "video: " + out.string();
  return result;
}

}  // namespace basereact
