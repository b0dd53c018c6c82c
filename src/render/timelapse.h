// Time-lapse figures of a run (the paper's Figs. 6-7): the robot at several instants in one
// image, earlier poses fainter, the desired end-effector path dashed with an arrow.
//
// Built from a run directory alone (model.xml, log.csv, summary.json), so any past run can be
// drawn. Scene composition:
//   1. the static geoms (the station, a welded base) once, the floor left out;
//   2. for each chosen instant k = 0..N-1, the state from the log row nearest t_k, and every
//      moving geom (arm links, a floating base, wheels, proof masses, a counter-arm) with its
//      colour blended towards white by 1 - s_k (s_k rising from `faintest` to 1);
//   3. the desired path (ee_ref columns) as a dashed line and arrow;
//   4. the camera moved, keeping its direction, to frame all of it (option `fit`);
//   5. each pose's geoms moved towards the camera along their line of sight (their image does
//      not move) by 2 mm per pose, and the path by 10 cm more, so later poses are drawn over
//      earlier ones and the path over everything;
//   6. a white backdrop behind the scene, facing the camera.
#ifndef BASEREACT_RENDER_TIMELAPSE_H_
#define BASEREACT_RENDER_TIMELAPSE_H_

#include <mujoco/mujoco.h>

#include <vector>

#include "render/offscreen.h"
#include "render/replay.h"

namespace basereact {

struct TimelapseOptions {
  int poses = 8;                   // instants, evenly spaced over [0, maneuver_time], ends included
  int width = 1200, height = 900;  // pixels
  CameraChoice camera;             // default: the model's first camera
  double faintest = 0.25;          // colour strength of the first pose (the last has 1)
  bool show_path = true;
  bool fit = true;      // move the camera (same direction) to frame what is drawn
  double margin = 1.1;  // with fit: the drawing's extent times this fills the image
};

// Composes the time-lapse scene of `run` in `renderer` (made for run.model() at the image size)
// without drawing it; `times` (optional) receives the instants composed (s). For tests and
// tools that inspect the scene (renderer->SceneGeomIds()). Throws as RenderTimelapse.
void ComposeTimelapse(const RunReplay& run, const TimelapseOptions& options,
                      SceneRenderer* renderer, std::vector<double>* times = nullptr);

// Renders the time-lapse of `run`; `times` (optional) receives the instants drawn (s). Throws
// InputError for fewer than 1 pose or faintest outside (0, 1].
Image RenderTimelapse(const RunReplay& run, const TimelapseOptions& options,
                      std::vector<double>* times = nullptr);

}  // namespace basereact

#endif  // BASEREACT_RENDER_TIMELAPSE_H_
