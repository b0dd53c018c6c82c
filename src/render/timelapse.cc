#include "render/timelapse.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/overlay.h"
#include "sys/errors.h"

namespace basereact {
namespace {

// A scene geom's frame axis `i` (world), from its row-major orientation.
Eigen::Vector3d GeomAxis(const mjvGeom& g, int i) {
  return Eigen::Vector3d(g.mat[i], g.mat[3 + i], g.mat[6 + i]);
}

// The centre of a scene geom (m). An arrow's pos is its tail; it extends size[2] along z.
Eigen::Vector3d GeomCenter(const mjvGeom& g) {
  Eigen::Vector3d p(g.pos[0], g.pos[1], g.pos[2]);
  if (g.type == mjGEOM_ARROW) p += 0.5 * g.size[2] * GeomAxis(g, 2);
  return p;
}

// Half the extent of a scene geom along unit direction u (m): boxes, ellipsoids and
// cylinders by their box, capsules by their segment plus radius, anything else by a sphere.
double GeomExtent(const mjvGeom& g, const Eigen::Vector3d& u) {
  double along[3];
  for (int i = 0; i < 3; ++i) along[i] = std::abs(u.dot(GeomAxis(g, i)));
  switch (g.type) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      return along[0] * g.size[0] + along[1] * g.size[1] + along[2] * g.size[2];
    case mjGEOM_CYLINDER:
      return (along[0] + along[1]) * g.size[0] + along[2] * g.size[2];
    case mjGEOM_CAPSULE:
      return along[2] * g.size[2] + g.size[0];
    case mjGEOM_ARROW:
      return along[2] * 0.5 * g.size[2] + g.size[0];
    default:
      return g.size[0];
  }
}

// The camera a time-lapse is drawn from: position, view direction, up (world) and vertical
// field of view (rad).
struct ViewFrame {
  Eigen::Vector3d pos, forward, up;
  double fovy = 0;
};

void CheckTimelapseOptions(const TimelapseOptions& options) {
  if (options.poses < 1) {
    throw InputError(fmt::format("time-lapse: poses must be >= 1, got {}", options.poses));
  }
  if (!(options.faintest > 0 && options.faintest <= 1)) {
    throw InputError(
        fmt::format("time-lapse: faintest must be in (0, 1], got {}", options.faintest));
  }
}

// `n` instants evenly spread over the maneuver (its end when n = 1) (s).
std::vector<double> PoseInstants(const RunReplay& run, int n) {
  std::vector<double> instants;
  for (int k = 0; k < n; ++k) {
    instants.push_back(n == 1 ? run.maneuver_time() : run.maneuver_time() * k / (n - 1));
  }
  return instants;
}

// Step 1: the static geoms once, without the floor.
void AddStaticGeoms(SceneRenderer* renderer, mjvOption* opt, mjvPerturb* perturb, mjvScene* scene) {
  mjv_addGeoms(renderer->model(), renderer->data(), opt, perturb, mjCAT_STATIC, scene);
  int kept = 0;
  for (int i = 0; i < scene->ngeom; ++i) {
    if (scene->geoms[i].type != mjGEOM_PLANE) scene->geoms[kept++] = scene->geoms[i];
  }
  scene->ngeom = kept;
}

// Step 2: the moving geoms at each instant, pose k's colours blended towards white (the first at
// `faintest` strength, the last at full). Returns where each pose's geoms begin, and the end.
std::vector<int> AddFadedPoses(const RunReplay& run, const std::vector<double>& instants,
                               double faintest, mjData* state, SceneRenderer* renderer,
                               mjvOption* opt, mjvPerturb* perturb, mjvScene* scene) {
  const int n = static_cast<int>(instants.size());
  std::vector<int> begin;
  for (int k = 0; k < n; ++k) {
    run.SetState(run.RowAt(instants[k]), state);
    renderer->SetState(state);
    begin.push_back(scene->ngeom);
    mjv_addGeoms(renderer->model(), renderer->data(), opt, perturb, mjCAT_DYNAMIC, scene);
    const double s = n == 1 ? 1.0 : faintest + (1 - faintest) * k / (n - 1);
    for (int i = begin.back(); i < scene->ngeom; ++i) {
      mjvGeom& g = scene->geoms[i];
      for (int c = 0; c < 3; ++c) g.rgba[c] = static_cast<float>(1 - s * (1 - g.rgba[c]));
    }
  }
  begin.push_back(scene->ngeom);
  return begin;
}

// Step 4: frame what was drawn: the same view direction, moved so that the geoms' bounding
// spheres fill the image with `margin`; moves view->pos and the scene's cameras.
void FitCamera(double margin, double aspect, ViewFrame* view, mjvScene* scene) {
  const Eigen::Vector3d right = view->forward.cross(view->up);
  const Eigen::Vector3d axes[3] = {right, view->up, view->forward};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = 0; i < scene->ngeom; ++i) {
    const Eigen::Vector3d center = GeomCenter(scene->geoms[i]) - view->pos;
    for (int a = 0; a < 3; ++a) {
      const double c = center.dot(axes[a]), r = GeomExtent(scene->geoms[i], axes[a]);
      lo(a) = std::min(lo(a), c - r);
      hi(a) = std::max(hi(a), c + r);
    }
  }
  const double t = std::tan(0.5 * view->fovy);
  const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  // the nearest face of the drawing's box fills the image (times the margin)
  const double distance = margin * std::max(half.y() / t, half.x() / (t * aspect));
  view->pos += mid.x() * right + mid.y() * view->up + (lo.z() - distance) * view->forward;
  for (mjvGLCamera& c : scene->camera) {
    for (int i = 0; i < 3; ++i) c.pos[i] = static_cast<float>(view->pos(i));
  }
}

// Moves geoms [from, to) towards the camera along their line of sight (so that their image does
// not move) by `distance` (m), at most half their distance from the camera.
void MoveTowardsCamera(const Eigen::Vector3d& cam_pos, int from, int to, double distance,
                       mjvScene* scene) {
  for (int i = from; i < to; ++i) {
    mjvGeom& g = scene->geoms[i];
    Eigen::Vector3d p(g.pos[0], g.pos[1], g.pos[2]);
    const Eigen::Vector3d ray = p - cam_pos;
    p -= std::min(distance, 0.5 * ray.norm()) * ray.normalized();
    for (int c = 0; c < 3; ++c) g.pos[c] = static_cast<float>(p(c));
  }
}

// Step 6: a white backdrop facing the camera, behind the farthest geom (when the scene has room).
void AddBackdrop(const ViewFrame& view, double aspect, mjvScene* scene) {
  double far = 0;
  for (int i = 0; i < scene->ngeom; ++i) {
    const mjvGeom& g = scene->geoms[i];
    far = std::max(far, (GeomCenter(g) - view.pos).dot(view.forward) + GeomExtent(g, view.forward));
  }
  if (scene->ngeom >= scene->maxgeom) return;
  const double distance = far + 1.0;
  const double half = 1.5 * distance * std::tan(0.5 * view.fovy) * std::max(1.0, aspect);
  mjvGeom* g = scene->geoms + scene->ngeom;
  const float white[4] = {1, 1, 1, 1};
  const mjtNum size[3] = {half, half, 0.01};
  const Eigen::Vector3d right = view.forward.cross(view.up);
  const Eigen::Vector3d center = view.pos + distance * view.forward;
  const mjtNum pos[3] = {center.x(), center.y(), center.z()};
  mjtNum mat[9];
  for (int i = 0; i < 3; ++i) {
    mat[3 * i + 0] = right(i);
    mat[3 * i + 1] = view.up(i);
    mat[3 * i + 2] = view.forward(i);
  }
  mjv_initGeom(g, mjGEOM_BOX, size, pos, mat, white);
  g->category = mjCAT_DECOR;
  g->emission = 1;
  g->specular = 0;
  g->segid = scene->ngeom;
  ++scene->ngeom;
}

}  // namespace

Image RenderTimelapse(const RunReplay& run, const TimelapseOptions& options,
                      std::vector<double>* times) {
  SceneRenderer renderer(run.model(), options.width, options.height, options.camera);
  ComposeTimelapse(run, options, &renderer, times);
  return renderer.RenderScene();
}

void ComposeTimelapse(const RunReplay& run, const TimelapseOptions& options,
                      SceneRenderer* renderer_ptr, std::vector<double>* times) {
  SceneRenderer& renderer = *renderer_ptr;
  CheckTimelapseOptions(options);
  DataPtr state = MakeData(run.model());
  const int n = options.poses;
  const std::vector<double> instants = PoseInstants(run, n);
  if (times) *times = instants;

  // 1. camera and lights at the first instant; the static geoms once, without the floor
  run.SetState(run.RowAt(instants[0]), state.get());
  mjvScene* scene = renderer.BeginScene(state.get());
  ViewFrame view;
  renderer.CameraFrame(&view.pos, &view.forward, &view.up, &view.fovy);
  mjvOption opt = renderer.options();
  mjvPerturb perturb;
  mjv_defaultPerturb(&perturb);
  AddStaticGeoms(&renderer, &opt, &perturb, scene);

  // 2. the moving geoms at each instant, faded (pose k's geoms are [begin[k], begin[k + 1]));
  //    begin[n] is where the path's decor begins
  std::vector<int> begin =
      AddFadedPoses(run, instants, options.faintest, state.get(), &renderer, &opt, &perturb, scene);

  // 3. the desired path
  if (options.show_path) renderer.AddSegments(DashedPath(run.DesiredPath(), PathStyle{}));
  begin.push_back(scene->ngeom);

  // 4. frame what was drawn
  const double aspect = double(renderer.width()) / renderer.height();
  if (options.fit && scene->ngeom > 0) FitCamera(options.margin, aspect, &view, scene);

  // 5. later poses in front of earlier ones, the path in front of all: each geom moved towards
  //    the camera by a few millimetres per pose, and the path by more than a link's radius
  const double kPoseShift = 0.002;  // m
  for (int k = 0; k < n; ++k) {
    MoveTowardsCamera(view.pos, begin[k], begin[k + 1], kPoseShift * (k + 1), scene);
  }
  MoveTowardsCamera(view.pos, begin[n], begin[n + 1], kPoseShift * (n + 1) + 0.1, scene);

  // 6. a white backdrop facing the camera, behind the farthest geom
  AddBackdrop(view, aspect, scene);
}

}  // namespace basereact
