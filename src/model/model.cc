#include "model/model.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "sys/errors.h"

namespace basereact {
namespace {

std::mutex g_warning_mutex;
std::atomic<std::uint64_t> g_last_parse{0};
std::optional<std::string> g_last_warning;

// Back to the innermost guard of this thread; never returns (MuJoCo would exit after it).
void OnMujocoError(const char* msg) {
  internal::MujocoGuard* guard = internal::CurrentMujocoGuard();
  if (guard) {
    std::snprintf(guard->message, sizeof(guard->message), "%s", msg);
    std::longjmp(guard->env, 1);
  }
  std::fprintf(stderr, "basereact: MuJoCo error outside a guarded call (a bug): %s\n", msg);
  std::abort();
}

void OnMujocoWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(g_warning_mutex);
  g_last_warning = msg;
}

constexpr const char* kWarningNames[mjNWARNING] = {
    "near-singular inertia matrix", "too many contacts",  "too many constraints",
    "too many visual geoms",        "bad number in qpos", "bad number in qvel",
    "bad number in qacc",           "bad number in ctrl",
};

}  // namespace

internal::MujocoGuard*& internal::CurrentMujocoGuard() {
  thread_local MujocoGuard* current = nullptr;
  return current;
}

int ConstraintRowsBound(const mjModel* m) {
  if (m->opt.disableflags & mjDSBL_CONSTRAINT) return 0;
  bool any_contype = false, any_conaffinity = false;
  for (int g = 0; g < m->ngeom; ++g) {
    any_contype = any_contype || m->geom_contype[g] != 0;
    any_conaffinity = any_conaffinity || m->geom_conaffinity[g] != 0;
  }
  const bool collides = m->npair > 0 || (any_contype && any_conaffinity);
  if (collides && !(m->opt.disableflags & mjDSBL_CONTACT)) return -1;
  return m->nv + m->njnt + 2 * m->ntendon + 6 * m->neq;
}

void FitConstraintCapacity(mjModel* m) {
  const int bound = ConstraintRowsBound(m);
  if (bound < 0 || m->njmax != kMujocoDefaultNjmax) return;
  m->njmax = std::min(m->njmax, std::max(bound, 16));
}

ModelPtr LoadModel(const std::filesystem::path& path) {
  InstallMujocoHandlers();
  if (!std::filesystem::exists(path)) {
    throw InputError(path.string() + ": model file not found");
  }
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    MujocoGuarded("mj_loadXML",
                  [&] { m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error)); });
  } catch (const RunError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  if (!m) throw InputError(path.string() + ": " + error);
  ++g_last_parse;
  FitConstraintCapacity(m);
  return ModelPtr(m);
}

ModelPtr LoadModelFromString(const std::string& xml) {
  InstallMujocoHandlers();
  // MuJoCo's VFS raises an error for an empty file (found by fuzz/scenario_fuzzer.cc)
  if (xml.empty()) throw InputError("inline model: empty MJCF");
  if (xml.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw InputError("inline model: too large");
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "inline_model.xml";
  int made = -1;
  MujocoGuarded("mj_makeEmptyFileVFS",
                [&] { made = mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())); });
  if (made != 0) {
    mj_deleteVFS(&vfs);
    throw InputError("inline model: cannot allocate virtual file");
  }
  int index = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  std::string guard_error;
  try {
    MujocoGuarded("mj_loadXML", [&] { m = mj_loadXML(name, &vfs, error, sizeof(error)); });
  } catch (const RunError& e) {
    guard_error = e.what();
  }
  mj_deleteVFS(&vfs);
  if (!guard_error.empty()) throw InputError("inline model: " + guard_error);
  if (!m) throw InputError(std::string("inline model: ") + error);
  ++g_last_parse;
  FitConstraintCapacity(m);
  return ModelPtr(m);
}

std::uint64_t LastParse() { return g_last_parse.load(); }

DataPtr MakeData(const mjModel* m) {
  InstallMujocoHandlers();
  mjData* d = nullptr;
  MujocoGuarded("mj_makeData", [&] { d = mj_makeData(m); });
  if (!d) throw RunError("mj_makeData failed");
  return DataPtr(d);
}

ModelPtr CopyModel(const mjModel* m) {
  InstallMujocoHandlers();
  mjModel* copy = nullptr;
  MujocoGuarded("mj_copyModel", [&] { copy = mj_copyModel(nullptr, m); });
  if (!copy) throw RunError("mj_copyModel failed");
  return ModelPtr(copy);
}

std::string ObjectName(const mjModel* m, int type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? name : mju_type2Str(type) + std::to_string(id);
}

std::string MujocoVersion() { return mj_versionString(); }

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

std::optional<std::string> TakeMujocoWarningText() {
  std::lock_guard<std::mutex> lock(g_warning_mutex);
  std::optional<std::string> out = std::move(g_last_warning);
  g_last_warning.reset();
  return out;
}

std::optional<std::string> DescribeWarnings(const mjData* d) {
  std::string out;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number > 0) {
      if (!out.empty()) out += "; ";
      out += std::string(kWarningNames[i]) + " (" + std::to_string(d->warning[i].number) +
             "x, info " + std::to_string(d->warning[i].lastinfo) + ")";
    }
  }
  if (out.empty()) return std::nullopt;
  if (auto text = TakeMujocoWarningText()) out += " — MuJoCo: " + *text;
  return out;
}

}  // namespace basereact
