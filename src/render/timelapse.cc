#include "render/timelapse.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "render/overlay.h"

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

}  // namespace

Image RenderTimelapse(const RunReplay& run, const TimelapseOptions& options, std::vector<double>* times) {
  SceneRenderer renderer(run.model(), options.width, options.height, options.camera);
  ComposeTimelapse(run, options, &renderer, times);
  return renderer.RenderScene();
}

void ComposeTimelapse(const RunReplay& run, const TimelapseOptions& options, SceneRenderer* renderer_ptr,
                      std::vector<double>* times) {
  SceneRenderer& renderer = *renderer_ptr;
  if (options.poses < 1) throw InputError(fmt::format("time-lapse: poses must be >= 1, got {}", options.poses));
  if (!(options.faintest > 0 && options.faintest <= 1)) {
    throw InputError(fmt::format("time-lapse: faintest must be in (0, 1], got {}", options.faintest));
  }
  const mjModel* m = run.model();
  DataPtr state = MakeData(m);
  const int n = options.poses;
  std::vector<double> instants;
  for (int k = 0; k < n; ++k) instants.push_back(n == 1 ? run.maneuver_time() : run.maneuver_time() * k / (n - 1));
  if (times) *times = instants;

  // 1. camera and lights at the first instant; the static geoms once, without the floor
  run.SetState(run.RowAt(instants[0]), state.get());
  mjvScene* scene = renderer.BeginScene(state.get());
  Eigen::Vector3d cam_pos, forward, up;
  double fovy = 0;
  renderer.CameraFrame(&cam_pos, &forward, &up, &fovy);
  mjvOption opt = renderer.options();
  mjvPerturb perturb;
  mjv_defaultPerturb(&perturb);
  mjv_addGeoms(renderer.model(), renderer.data(), &opt, &perturb, mjCAT_STATIC, scene);
  int kept = 0;
  for (int i = 0; i < scene->ngeom; ++i) {
    if (scene->geoms[i].type != mjGEOM_PLANE) scene->geoms[kept++] = scene->geoms[i];
  }
  scene->ngeom = kept;

  // 2. the moving geoms at each instant, faded (pose k's geoms are [begin[k], begin[k + 1]))
  std::vector<int> begin;
  for (int k = 0; k < n; ++k) {
    run.SetState(run.RowAt(instants[k]), state.get());
    renderer.SetState(state.get());
    begin.push_back(scene->ngeom);
    mjv_addGeoms(renderer.model(), renderer.data(), &opt, &perturb, mjCAT_DYNAMIC, scene);
    const double s = n == 1 ? 1.0 : options.faintest + (1 - options.faintest) * k / (n - 1);
    for (int i = begin.back(); i < scene->ngeom; ++i) {
      mjvGeom& g = scene->geoms[i];
      for (int c = 0; c < 3; ++c) g.rgba[c] = static_cast<float>(1 - s * (1 - g.rgba[c]));
    }
  }
  begin.push_back(scene->ngeom);  // the path's decor

  // 3. the desired path
  if (options.show_path) renderer.AddSegments(DashedPath(run.DesiredPath(), PathStyle{}));
  begin.push_back(scene->ngeom);

  // 4. frame what was drawn: the same view direction, moved so that the geoms' bounding
  //    spheres fill the image with a margin
  if (options.fit && scene->ngeom > 0) {
    const Eigen::Vector3d right = forward.cross(up);
    const Eigen::Vector3d axes[3] = {right, up, forward};
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int i = 0; i < scene->ngeom; ++i) {
      const Eigen::Vector3d center = GeomCenter(scene->geoms[i]) - cam_pos;
      for (int a = 0; a < 3; ++a) {
        const double c = center.dot(axes[a]), r = GeomExtent(scene->geoms[i], axes[a]);
        lo(a) = std::min(lo(a), c - r);
        hi(a) = std::max(hi(a), c + r);
      }
    }
    const double t = std::tan(0.5 * fovy), aspect = double(renderer.width()) / renderer.height();
    const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    // the nearest face of the drawing's box fills the image (times the margin)
    const double distance = options.margin * std::max(half.y() / t, half.x() / (t * aspect));
    cam_pos += mid.x() * right + mid.y() * up + (lo.z() - distance) * forward;
    for (mjvGLCamera& c : scene->camera) {
      for (int i = 0; i < 3; ++i) c.pos[i] = static_cast<float>(cam_pos(i));
    }
  }

  // 5. later poses in front of earlier ones, the path in front of all: each geom moved towards
  //    the camera along its line of sight (so its image does not move) by a few millimetres
  //    per pose, and the path by more than a link's radius
  auto towards_camera = [&](int from, int to, double distance) {
    for (int i = from; i < to; ++i) {
      mjvGeom& g = scene->geoms[i];
      Eigen::Vector3d p(g.pos[0], g.pos[1], g.pos[2]);
      const Eigen::Vector3d ray = p - cam_pos;
      p -= std::min(distance, 0.5 * ray.norm()) * ray.normalized();
      for (int c = 0; c < 3; ++c) g.pos[c] = static_cast<float>(p(c));
    }
  };
  const double kPoseShift = 0.002;  // m
  for (int k = 0; k < n; ++k) towards_camera(begin[k], begin[k + 1], kPoseShift * (k + 1));
  towards_camera(begin[n], begin[n + 1], kPoseShift * (n + 1) + 0.1);

  // 6. a white backdrop facing the camera, behind the farthest geom
  double far = 0;
  for (int i = 0; i < scene->ngeom; ++i) {
    const mjvGeom& g = scene->geoms[i];
    far = std::max(far, (GeomCenter(g) - cam_pos).dot(forward) + GeomExtent(g, forward));
  }
  if (scene->ngeom < scene->maxgeom) {
    const double distance = far + 1.0;
    const double half = 1.5 * distance * std::tan(0.5 * fovy) * std::max(1.0, double(renderer.width()) / renderer.height());
    mjvGeom* g = scene->geoms + scene->ngeom;
    const float white[4] = {1, 1, 1, 1};
    const mjtNum size[3] = {half, half, 0.01};
    const Eigen::Vector3d right = forward.cross(up), center = cam_pos + distance * forward;
    const mjtNum pos[3] = {center.x(), center.y(), center.z()};
    mjtNum mat[9];
    for (int i = 0; i < 3; ++i) {
      mat[3 * i + 0] = right(i);
      mat[3 * i + 1] = up(i);
      mat[3 * i + 2] = forward(i);
    }
    mjv_initGeom(g, mjGEOM_BOX, size, pos, mat, white);
    g->category = mjCAT_DECOR;
    g->emission = 1;
    g->specular = 0;
    g->segid = scene->ngeom;
    ++scene->ngeom;
  }
}

}  // namespace basereact
