#include "render/offscreen.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sys/errors.h"

namespace basereact {
namespace {

// OSMesa, loaded when the first renderer is made: a process that renders nothing (a run, a
// bench's children) never loads it, nor the LLVM it pulls in (~20 ms per process start). Loaded
// RTLD_GLOBAL, so that MuJoCo's GL loader (mjr_makeContext) finds its GL entry points.
struct OsMesaApi {
  OSMesaContext (*create_context_ext)(GLenum, GLint, GLint, GLint, OSMesaContext) = nullptr;
  void (*destroy_context)(OSMesaContext) = nullptr;
  OSMesaContext (*get_current_context)() = nullptr;
  GLboolean (*make_current)(OSMesaContext, void*, GLenum, GLsizei, GLsizei) = nullptr;
};

// The loaded API; throws std::runtime_error naming the library and dlerror's reason.
const OsMesaApi& OsMesa() {
  static const OsMesaApi api = [] {
    void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) {
      throw std::runtime_error(std::string("OSMesa cannot be loaded (Debian: libosmesa6): ") +
                               dlerror());
    }
    OsMesaApi a;
    auto symbol = [lib](auto* fn, const char* name) {
      *fn = reinterpret_cast<std::remove_pointer_t<decltype(fn)>>(dlsym(lib, name));
      if (!*fn) throw std::runtime_error(std::string("OSMesa lacks ") + name);
    };
    symbol(&a.create_context_ext, "OSMesaCreateContextExt");
    symbol(&a.destroy_context, "OSMesaDestroyContext");
    symbol(&a.get_current_context, "OSMesaGetCurrentContext");
    symbol(&a.make_current, "OSMesaMakeCurrent");
    return a;  // the library stays loaded for the process
  }();
  return api;
}

}  // namespace

struct SceneRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> window;  // OSMesa's default framebuffer (we draw offscreen)
  ~Gl() {
    if (context) OsMesa().destroy_context(context);
  }
};

std::vector<std::string> CameraNames(const mjModel* m) {
  std::vector<std::string> names;
  for (int i = 0; i < m->ncam; ++i) names.push_back(ObjectName(m, mjOBJ_CAMERA, i));
  names.push_back("free");
  return names;
}

SceneRenderer::SceneRenderer(const mjModel* m, int width, int height, const CameraChoice& camera)
    : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw InputError("image size must be positive, got " + std::to_string(width) + "x" +
                     std::to_string(height));
  }
  // 1. the model copy, with an offscreen buffer at least as large as the image (a larger
  //    viewport would be cropped silently)
  model_ = CopyModel(m);
  model_->vis.global.offwidth = std::max(model_->vis.global.offwidth, width);
  model_->vis.global.offheight = std::max(model_->vis.global.offheight, height);
  data_ = MakeData(model_.get());

  // 2. the camera
  mjv_defaultCamera(&camera_);
  if (camera.name == "free" || (camera.name.empty() && m->ncam == 0)) {
    mjv_defaultFreeCamera(model_.get(), &camera_);
    camera_name_ = "free";
  } else {
    int id = camera.name.empty() ? 0 : mj_name2id(m, mjOBJ_CAMERA, camera.name.c_str());
    if (id < 0) {
      std::string known;
      for (const std::string& n : CameraNames(m)) known += (known.empty() ? "" : ", ") + n;
      throw InputError("unknown camera '" + camera.name + "' (this model has: " + known + ")");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = id;
    camera_name_ = ObjectName(m, mjOBJ_CAMERA, id);
  }
  mjv_defaultOption(&options_);
  mjv_defaultPerturb(&perturb_);

  // 3. OSMesa: create and make current before mjr_makeContext
  gl_ = std::make_unique<Gl>();
  gl_->context = OsMesa().create_context_ext(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: cannot create a context");
  gl_->window.resize(4 * 64 * 64);
  MakeCurrent();

  // 4. MuJoCo's scene and rendering context
  mjv_defaultScene(&scene_);
  MujocoGuarded("mjv_makeScene", [&] { mjv_makeScene(model_.get(), &scene_, 4000); });
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = 0;
  mjr_defaultContext(&context_);
  try {
    MujocoGuarded("mjr_makeContext",
                  [&] { mjr_makeContext(model_.get(), &context_, mjFONTSCALE_100); });
  } catch (...) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("MuJoCo: offscreen framebuffer not available");
  }
  rgb_.resize(3 * static_cast<size_t>(width_) * height_);
}

SceneRenderer::~SceneRenderer() {
  // the context current for freeing its GL objects; a failure here cannot be reported
  if (OsMesa().get_current_context() != gl_->context) {
    OsMesa().make_current(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, 64, 64);
  }
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::MakeCurrent() {
  if (OsMesa().get_current_context() == gl_->context) return;
  if (!OsMesa().make_current(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, 64, 64)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
}

void SceneRenderer::SetState(const mjData* d) {
  mjModel* m = model_.get();
  mjData* own = data_.get();
  own->time = d->time;
  std::memcpy(own->qpos, d->qpos, sizeof(mjtNum) * m->nq);
  std::memcpy(own->qvel, d->qvel, sizeof(mjtNum) * m->nv);
  if (m->na) std::memcpy(own->act, d->act, sizeof(mjtNum) * m->na);
  if (m->nmocap) {
    std::memcpy(own->mocap_pos, d->mocap_pos, sizeof(mjtNum) * 3 * m->nmocap);
    std::memcpy(own->mocap_quat, d->mocap_quat, sizeof(mjtNum) * 4 * m->nmocap);
  }
  mj_kinematics(m, own);
  mj_comPos(m, own);
  mj_camlight(m, own);
}

mjvScene* SceneRenderer::BeginScene(const mjData* d) {
  SetState(d);
  // camera and lights, no geoms
  mjv_updateScene(model_.get(), data_.get(), &options_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  scene_.ngeom = 0;
  last_camera_ = mjv_averageCamera(scene_.camera, scene_.camera + 1);
  return &scene_;
}

void SceneRenderer::CameraFrame(Eigen::Vector3d* pos, Eigen::Vector3d* forward, Eigen::Vector3d* up,
                                double* fovy) const {
  const mjvGLCamera& c = last_camera_;
  *pos = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
  *forward = Eigen::Vector3d(c.forward[0], c.forward[1], c.forward[2]).normalized();
  *up = Eigen::Vector3d(c.up[0], c.up[1], c.up[2]).normalized();
  *fovy = 2 * std::atan(0.5 * (c.frustum_top - c.frustum_bottom) / c.frustum_near);
}

void SceneRenderer::AddSegments(const std::vector<Segment>& segments) {
  for (const Segment& s : segments) {
    if (scene_.ngeom >= scene_.maxgeom) break;  // MuJoCo's own policy: drop what does not fit
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    mjv_initGeom(g, mjGEOM_NONE, nullptr, nullptr, nullptr, s.rgba);
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->emission = 0.4f;
    mjv_makeConnector(g, s.arrow ? mjGEOM_ARROW : mjGEOM_CAPSULE, s.width, s.a.x(), s.a.y(),
                      s.a.z(), s.b.x(), s.b.y(), s.b.z());
    g->segid = scene_.ngeom;
    ++scene_.ngeom;
  }
}

Image SceneRenderer::Render(const mjData* d, const std::vector<Segment>& overlay) {
  MakeCurrent();
  BeginScene(d);
  mjv_addGeoms(model_.get(), data_.get(), &options_, &perturb_, mjCAT_ALL, &scene_);
  AddSegments(overlay);
  return RenderScene();
}

Image SceneRenderer::RenderScene() {
  MakeCurrent();
  mjrRect viewport = {0, 0, width_, height_};
  MujocoGuarded("mjr_render", [&] { mjr_render(viewport, &scene_, &context_); });
  last_camera_ = mjv_averageCamera(scene_.camera, scene_.camera + 1);
  return ReadImage();
}

Image SceneRenderer::ReadImage() {
  mjrRect viewport = {0, 0, width_, height_};
  mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
  // OpenGL rows are bottom-up
  Image image;
  image.width = width_;
  image.height = height_;
  image.rgb.resize(rgb_.size());
  const size_t row = 3 * static_cast<size_t>(width_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(&image.rgb[row * y], &rgb_[row * (height_ - 1 - y)], row);
  }
  return image;
}

PixelPoint SceneRenderer::Project(const Eigen::Vector3d& p) const {
  // the pinhole of mjr_render: glFrustum(center -+ halfwidth, bottom, top, near), where the
  // half-width matches the viewport's aspect ratio
  const mjvGLCamera& c = last_camera_;
  Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]),
      forward(c.forward[0], c.forward[1], c.forward[2]), up(c.up[0], c.up[1], c.up[2]);
  Eigen::Vector3d right = forward.cross(up);
  Eigen::Vector3d v = p - pos;
  PixelPoint out;
  out.depth = v.dot(forward);
  if (out.depth <= 0) return out;
  const double xn = v.dot(right) * c.frustum_near / out.depth;
  const double yn = v.dot(up) * c.frustum_near / out.depth;
  const double half_h = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double half_w = half_h * width_ / height_;
  out.x = (xn - (c.frustum_center - half_w)) / (2 * half_w) * width_;
  out.y = (c.frustum_top - yn) / (2 * half_h) * height_;
  out.visible = out.x >= 0 && out.x < width_ && out.y >= 0 && out.y < height_;
  return out;
}

std::vector<int> SceneRenderer::GeomIds(const mjData* d) {
  MakeCurrent();
  BeginScene(d);
  mjv_addGeoms(model_.get(), data_.get(), &options_, &perturb_, mjCAT_ALL, &scene_);
  return SceneGeomIds();
}

std::vector<int> SceneRenderer::SceneGeomIds() {
  // transparent geoms (alpha < 1) are left out: what they cover stays visible
  std::vector<mjvGeom> all(scene_.geoms, scene_.geoms + scene_.ngeom);
  int kept = 0;
  for (const mjvGeom& g : all) {
    if (g.rgba[3] < 1) continue;
    scene_.geoms[kept] = g;
    scene_.geoms[kept].segid = kept;
    ++kept;
  }
  scene_.ngeom = kept;
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  Image image = RenderScene();
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  // colour = segid + 1, little-endian over r, g, b; black is the background
  std::vector<int> ids(static_cast<size_t>(width_) * height_, -1);
  for (size_t i = 0; i < ids.size(); ++i) {
    const unsigned char* px = &image.rgb[3 * i];
    int segid = (px[0] | (px[1] << 8) | (px[2] << 16)) - 1;
    if (segid >= 0 && segid < scene_.ngeom && scene_.geoms[segid].objtype == mjOBJ_GEOM) {
      ids[i] = scene_.geoms[segid].objid;
    }
  }
  // the scene as it was
  std::copy(all.begin(), all.end(), scene_.geoms);
  scene_.ngeom = static_cast<int>(all.size());
  return ids;
}

}  // namespace basereact
