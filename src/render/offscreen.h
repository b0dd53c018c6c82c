// Headless rendering of a MuJoCo model with OSMesa (software OpenGL: no display, no GPU).
//
// A SceneRenderer owns a copy of the model (so it can enlarge the offscreen buffer and restyle
// geoms without touching the simulated model), an OSMesa context, MuJoCo's mjrContext and an
// mjvScene. Rendering a state:
//   1. copy the caller's mjData into the renderer's own (the simulation is never touched);
//   2. mjv_updateScene from the chosen camera;
//   3. optional overlays (the desired path, time-lapse poses) appended as decor geoms;
//   4. mjr_render into the offscreen framebuffer, mjr_readPixels, flip rows to top-down.
// Shadows, reflections and the skybox are off: they are expensive in llvmpipe
// (docs/pictures.md) and add nothing to a kinematic picture. One renderer per thread; several
// renderers may share a thread (each makes its own context current before drawing).
#ifndef BASEREACT_RENDER_OFFSCREEN_H_
#define BASEREACT_RENDER_OFFSCREEN_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "render/image.h"

namespace basereact {

// Which view to render: a camera of the model (by name) or MuJoCo's free camera framing the
// model's extent. The default is the model's first camera, else the free camera.
struct CameraChoice {
  std::string name;  // empty: the default; "free": the free camera; else a model camera's name
};

// The names a user may pass to --camera for `m`: its cameras, then "free".
std::vector<std::string> CameraNames(const mjModel* m);

// A pixel position in an image (x right, y down, origin at the top-left corner, in pixels);
// `visible` is false behind the camera or outside the image.
struct PixelPoint {
  double x = 0, y = 0;
  double depth = 0;  // distance along the camera's forward axis (m)
  bool visible = false;
};

// A decor line segment drawn into the scene (the desired path, arrows): world frame, metres.
struct Segment {
  Eigen::Vector3d a, b;
  double width = 0.01;  // capsule radius (m)
  float rgba[4] = {0, 0, 0, 1};
  bool arrow = false;  // an arrow from a to b instead of a capsule
};

class SceneRenderer {
 public:
  // Renders `m` (copied) at width x height pixels. Throws InputError for an unknown camera or a
  // non-positive size, std::runtime_error when OSMesa or MuJoCo's renderer cannot start.
  SceneRenderer(const mjModel* m, int width, int height, const CameraChoice& camera = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& camera_name() const { return camera_name_; }
  // The renderer's own model copy (restyle geom_rgba here before rendering, e.g. for figures).
  mjModel* model() { return model_.get(); }

  // Renders the state in `d` (a state of the model given at construction; only qpos, qvel,
  // act, mocap and time are read, then mj_kinematics and friends recomputed on the copy) with
  // `overlay` segments drawn on top of the scene.
  Image Render(const mjData* d, const std::vector<Segment>& overlay = {});

  // Renders the scene as it stands (after the caller filled scene() through BeginScene and
  // its own mjv_addGeoms calls); lights and camera are taken from the last BeginScene.
  Image RenderScene();
  // Starts a custom scene at state `d`: camera and lights set, no geoms. Returns the scene and
  // the renderer's data (set to `d`'s state, kinematics computed) for mjv_addGeoms calls.
  mjvScene* BeginScene(const mjData* d);
  mjData* data() { return data_.get(); }
  // Sets the renderer's data to the state in `d` (qpos, qvel, act, mocap, time) and computes
  // the positions of bodies, geoms, sites, cameras and lights.
  void SetState(const mjData* d);
  // The camera of the scene being built (valid after BeginScene): position (m), unit forward
  // and up directions (world frame), vertical field of view (rad).
  void CameraFrame(Eigen::Vector3d* pos, Eigen::Vector3d* forward, Eigen::Vector3d* up,
                   double* fovy) const;
  const mjvOption& options() const { return options_; }
  void AddSegments(const std::vector<Segment>& segments);

  // The pixel at which world point `p` (m) appears in the last rendered image.
  PixelPoint Project(const Eigen::Vector3d& p) const;

  // Segmentation render of `d`: for every pixel, the model geom id it shows, or -1 (background
  // or a decor geom). Row-major, top-down, width x height. Transparent geoms (alpha < 1, like
  // the floating bases' housing) are left out, as they hide nothing.
  std::vector<int> GeomIds(const mjData* d);
  // The same for the scene as it stands (after BeginScene and the caller's geoms).
  std::vector<int> SceneGeomIds();

 private:
  void MakeCurrent();
  void SetCamera();
  Image ReadImage();

  ModelPtr model_;
  DataPtr data_;
  int width_, height_;
  std::string camera_name_;
  mjvCamera camera_;
  mjvOption options_;
  mjvPerturb perturb_;
  mjvScene scene_;
  mjrContext context_;
  struct Gl;
  std::unique_ptr<Gl> gl_;
  std::vector<unsigned char> rgb_;
  mjvGLCamera last_camera_{};
};

}  // namespace basereact

#endif  // BASEREACT_RENDER_OFFSCREEN_H_
