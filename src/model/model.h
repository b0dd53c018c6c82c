/// \file
/// RAII owners for mjModel / mjData, model loading, and MuJoCo message handling.
#ifndef BASEREACT_MODEL_MODEL_H_
#define BASEREACT_MODEL_MODEL_H_

#include <mujoco/mujoco.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "sys/errors.h"

namespace basereact {

/// Deletes an mjModel (mj_deleteModel).
struct ModelDeleter {
  /// \param[in] m  the model to free (may be null)
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
/// Deletes an mjData (mj_deleteData).
struct DataDeleter {
  /// \param[in] d  the data to free (may be null)
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;  ///< an owned mjModel
using DataPtr = std::unique_ptr<mjData, DataDeleter>;     ///< an owned mjData

/// MuJoCo 2.2.2's constraint capacity when a model does not set `<size njmax>`.
inline constexpr int kMujocoDefaultNjmax = 500;

/// The most constraint rows `m` can make when none of its geoms can collide (contacts disabled,
/// or no geom with a contype or none with a conaffinity, and no explicit pair): one per dof
/// (friction loss) and per joint (its limit), two per tendon (limit, friction loss), six per
/// equality (a weld's); -1 when contacts can occur (no bound).
/// \param[in] m  the model
/// \return the bound (>= 0), or -1
int ConstraintRowsBound(const mjModel* m);

/// Sizes the constraint arrays of every mjData of `m` to what it can use: a model at MuJoCo's
/// default njmax (500) whose ConstraintRowsBound is smaller gets njmax = max(bound, 16). Every
/// mj_makeData zeroes njmax-sized arrays (efc_AR is njmax x njmax): 1.7 ms per mjData at 500 rows
/// here against 0.07 ms at 50, several per run. MuJoCo checks the rows it makes against m->njmax,
/// so a wrong bound would be a warning (a RunError), never an overflow. LoadModel and
/// LoadModelFromString call it; nothing is simulated differently.
/// \param[in,out] m  the model; its njmax may shrink
void FitConstraintCapacity(mjModel* m);

/// Loads an MJCF file. Throws InputError naming the file and MuJoCo's message on failure.
/// \param[in] path  the MJCF file (relative paths against the working directory)
/// \return the compiled model (FitConstraintCapacity applied), never null
ModelPtr LoadModel(const std::filesystem::path& path);

/// Compiles MJCF given as a string (through a virtual file system); for tests and tools.
/// Throws InputError with MuJoCo's message on failure.
/// \param[in] xml  the MJCF text
/// \return the compiled model (FitConstraintCapacity applied), never null
ModelPtr LoadModelFromString(const std::string& xml);

/// Which MJCF parse MuJoCo holds as its last: LoadModel and LoadModelFromString number their
/// successful parses 1, 2, ... process-wide, and mj_saveLastXML writes the one numbered
/// LastParse() (MuJoCo keeps only the model it parsed last). A caller that records
/// LastParse() after loading a model can save it without parsing its source again, as long as
/// the number has not moved. 0 before any parse.
/// \return the number of the last successful parse
std::uint64_t LastParse();

/// Allocates mjData for `m`; never null (RunError on a MuJoCo error).
/// \param[in] m  the model
/// \return its data (mj_makeData: qpos at qpos0), owned
DataPtr MakeData(const mjModel* m);

/// A copy of `m`; never null (RunError on a MuJoCo error).
/// \param[in] m  the model to copy
/// \return the copy, owned
ModelPtr CopyModel(const mjModel* m);

/// The name of object `id` of `type` (mjtObj), or e.g. "actuator3" when it has none.
/// \param[in] m  the model
/// \param[in] type  the object type (an mjtObj value, e.g. mjOBJ_ACTUATOR)
/// \param[in] id  the object's id (0-based, of that type)
/// \return its name, or the type's name followed by `id`
std::string ObjectName(const mjModel* m, int type, int id);

/// "2.2.2": the version of the MuJoCo library linked at run time.
/// \return mj_versionString()
std::string MujocoVersion();

/// Installs MuJoCo's error and warning handlers (process-wide, idempotent). A MuJoCo error
/// raised inside MujocoGuarded (below) returns there and becomes a RunError; MuJoCo is C, so no
/// exception ever unwinds through its frames and the library never exits the process. An error
/// outside any guard is a basereact bug: its message goes to stderr and the process aborts.
/// Warnings are recorded (TakeMujocoWarningText) instead of written to MUJOCO_LOG.TXT.
void InstallMujocoHandlers();

namespace internal {
/// One active guard of this thread (a stack through `previous`).
struct MujocoGuard {
  std::jmp_buf env;       ///< where the error handler jumps back to
  char message[1024];     ///< MuJoCo's message
  MujocoGuard* previous;  ///< the enclosing guard (null: none)
};
/// The innermost active guard of this thread (null: none).
/// \return a reference to the thread-local pointer (null: none)
MujocoGuard*& CurrentMujocoGuard();
}  // namespace internal

/// Runs `calls`, a sequence of MuJoCo calls, so that a MuJoCo error inside them (mju_error:
/// stack overflow from a small `<size nstack>`, allocation failure, a bad framebuffer, ...) throws
/// RunError("MuJoCo error in WHAT: MESSAGE") here. The handler longjmps back to this frame,
/// skipping the frames in between: `calls` must not own C++ objects with destructors (plain
/// MuJoCo calls on existing buffers, as at every call site).
/// \tparam F  a callable taking no arguments
/// \param[in] what  names the calls in the error message
/// \param[in] calls  the MuJoCo calls
template <typename F>
void MujocoGuarded(const char* what, F&& calls) {
  internal::MujocoGuard guard;
  guard.message[0] = '\0';
  guard.previous = internal::CurrentMujocoGuard();
  internal::CurrentMujocoGuard() = &guard;
  if (setjmp(guard.env) == 0) {
    calls();
    internal::CurrentMujocoGuard() = guard.previous;
    return;
  }
  internal::CurrentMujocoGuard() = guard.previous;
  throw RunError(std::string("MuJoCo error in ") + what + ": " + guard.message);
}

/// The last warning text MuJoCo reported through mju_warning since the last call, if any.
/// \return the text, or std::nullopt when none was reported (this clears it)
std::optional<std::string> TakeMujocoWarningText();

/// Describes the warnings raised in `d` (d->warning[i].number > 0), or nullopt when there are
/// none. Bad qpos/qvel/qacc/ctrl and singular inertia are what a run must fail on.
/// \param[in] d  the data whose warning counters are read
/// \return e.g. "bad number in qacc (3x, info 2)", joined by "; ", then MuJoCo's last warning;
///         std::nullopt when no counter is set
std::optional<std::string> DescribeWarnings(const mjData* d);

}  // namespace basereact

#endif  // BASEREACT_MODEL_MODEL_H_
