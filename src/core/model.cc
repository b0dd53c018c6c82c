#include "core/model.h"

#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "core/errors.h"

namespace basereact {
namespace {

std::mutex g_warning_mutex;
std::optional<std::string> g_last_warning;

void OnMujocoError(const char* msg) { throw RunError(std::string("MuJoCo error: ") + msg); }

void OnMujocoWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(g_warning_mutex);
  g_last_warning = msg;
}

constexpr const char* kWarningNames[mjNWARNING] = {
    "near-singular inertia matrix", "too many contacts",       "too many constraints",
    "too many visual geoms",        "bad number in qpos",      "bad number in qvel",
    "bad number in qacc",           "bad number in ctrl",
};

}  // namespace

ModelPtr LoadModel(const std::filesystem::path& path) {
  InstallMujocoHandlers();
  if (!std::filesystem::exists(path)) {
    throw InputError(path.string() + ": model file not found");
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw InputError(path.string() + ": " + error);
  return ModelPtr(m);
}

ModelPtr LoadModelFromString(const std::string& xml) {
  InstallMujocoHandlers();
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "inline_model.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0) {
    throw InputError("inline model: cannot allocate virtual file");
  }
  int index = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (!m) throw InputError(std::string("inline model: ") + error);
  return ModelPtr(m);
}

DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (!d) throw RunError("mj_makeData failed");
  return DataPtr(d);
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
