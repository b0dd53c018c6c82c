// Offscreen rendering speed: basereact's frame path against a bare OSMesa render loop of the same
// scene (Google Benchmark; frames per second as items_per_second).
//   build/bench/render_bench --benchmark_min_time=1
// The target (issue 5): FrameRecorder at 640x480 within 70% of the bare loop, i.e.
//   Recorder/<model> items_per_second >= 0.7 x Bare/<model> items_per_second, in the same run.
// Every case uses the same scene settings: the model's default camera, no shadows, reflections
// or skybox, the model's multisampling; the arm bent (every arm joint at 0.4 rad).
#include <GL/osmesa.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "model/model.h"
#include "render/frames.h"
#include "render/offscreen.h"
#include "sim/runner.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
constexpr int kWidth = 640, kHeight = 480;

struct Fixture {
  ModelPtr model;
  DataPtr data;
  explicit Fixture(const std::string& name) {
    model = LoadModel(fs::path(BASEREACT_DATA_DIR) / "models" / (name + ".xml"));
    data = MakeData(model.get());
    for (int j = 0; j < model->njnt; ++j) {
      const char* n = mj_id2name(model.get(), mjOBJ_JOINT, j);
      if (n && n[0] == 'j') data->qpos[model->jnt_qposadr[j]] = 0.4;
    }
    mj_forward(model.get(), data.get());
  }
};

// The bare loop: an OSMesa context, mjr_makeContext, and per frame mjv_updateScene, mjr_render
// and mjr_readPixels (rows left bottom-up, nothing written).
void BM_Bare(benchmark::State& state, std::string name) {
  Fixture f(name);
  mjModel* m = f.model.get();
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  std::vector<unsigned char> window(4 * 64 * 64);
  OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, 64, 64);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = 0;
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 4000);
  scn.flags[mjRND_SHADOW] = scn.flags[mjRND_REFLECTION] = scn.flags[mjRND_SKYBOX] = 0;
  mjrContext con;
  mjr_defaultContext(&con);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  std::vector<unsigned char> rgb(3 * kWidth * kHeight);
  mjrRect viewport = {0, 0, kWidth, kHeight};
  for (auto _ : state) {
    mjv_updateScene(m, f.data.get(), &opt, nullptr, &cam, mjCAT_ALL, &scn);
    mjr_render(viewport, &scn, &con);
    mjr_readPixels(rgb.data(), nullptr, viewport, &con);
    benchmark::DoNotOptimize(rgb[0]);
  }
  state.SetItemsProcessed(state.iterations());
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  OSMesaDestroyContext(ctx);
}

// SceneRenderer::Render: the state copied, kinematics recomputed, the scene updated, rendered,
// read and flipped top-down; no file.
void BM_Renderer(benchmark::State& state, std::string name) {
  Fixture f(name);
  SceneRenderer r(f.model.get(), kWidth, kHeight);
  for (auto _ : state) {
    Image image = r.Render(f.data.get());
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The whole `run --frames` path: FrameRecorder::OnSample for a frame per sample (render, then
// PNG encoding and writing on the recorder's writer thread), OnFinish waiting for the last file.
void BM_Recorder(benchmark::State& state, std::string name) {
  Fixture f(name);
  fs::path dir = fs::temp_directory_path() / ("basereact_render_bench_" + name);
  FrameOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.fps = 1000;  // one frame per 1 ms sample
  o.show_path = false;
  RunSetup setup;
  setup.model = f.model.get();
  RunInfo info;
  info.setup = &setup;
  Sample sample;
  sample.data = f.data.get();
  long frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    FrameRecorder recorder(dir, o);
    recorder.OnStart(info);  // the renderer's start-up is not a frame's cost
    state.ResumeTiming();
    for (int k = 0; k < 20; ++k) {
      sample.t = k * 1e-3;
      recorder.OnSample(sample);
    }
    recorder.OnFinish(RunResult{});
    frames += recorder.frames();
  }
  state.SetItemsProcessed(frames);
  fs::remove_all(dir);
}

}  // namespace

void RegisterBenchmarks() {
  for (const char* name : {"planar4_mounted", "spatial7_mounted_devices"}) {
    benchmark::RegisterBenchmark(("Bare/" + std::string(name)).c_str(), BM_Bare, name)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("Renderer/" + std::string(name)).c_str(), BM_Renderer, name)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("Recorder/" + std::string(name)).c_str(), BM_Recorder, name)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace basereact
