// RAII owners for mjModel / mjData, model loading, and MuJoCo message handling.
#ifndef BASEREACT_CORE_MODEL_H_
#define BASEREACT_CORE_MODEL_H_

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace basereact {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF file. Throws InputError naming the file and MuJoCo's message on failure.
ModelPtr LoadModel(const std::filesystem::path& path);

// Compiles MJCF given as a string (through a virtual file system); for tests and tools.
// Throws InputError with MuJoCo's message on failure.
ModelPtr LoadModelFromString(const std::string& xml);

// Allocates mjData for `m`; never null.
DataPtr MakeData(const mjModel* m);

// The name of object `id` of `type` (mjtObj), or e.g. "actuator3" when it has none.
std::string ObjectName(const mjModel* m, int type, int id);

// "2.2.2": the version of the MuJoCo library linked at run time.
std::string MujocoVersion();

// Installs handlers so that MuJoCo errors throw RunError (instead of exiting the process) and
// MuJoCo warnings are recorded (instead of written to MUJOCO_LOG.TXT). Idempotent; process-wide.
void InstallMujocoHandlers();

// The last warning text MuJoCo reported through mju_warning since the last call, if any.
std::optional<std::string> TakeMujocoWarningText();

// Describes the warnings raised in `d` (d->warning[i].number > 0), or nullopt when there are
// none. Bad qpos/qvel/qacc/ctrl and singular inertia are what a run must fail on.
std::optional<std::string> DescribeWarnings(const mjData* d);

}  // namespace basereact

#endif  // BASEREACT_CORE_MODEL_H_
