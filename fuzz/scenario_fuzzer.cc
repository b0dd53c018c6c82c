// libFuzzer target over what users feed basereact (scripts/fuzz.sh builds and runs it):
//   first byte % 3 == 0: the rest is a scenario file (TOML) -> LoadScenario, then PrepareRun
//                        (model loading, arm index, path and kinematic checks, planner settings)
//                   1: the rest is command-line option values, one per line, applied to
//                        example 1 as --set overrides (and parsed as --sweep axes, --size, list
//                        options) -> LoadScenario, PrepareRun
//                   2: the rest is MJCF -> LoadModelFromString, IndexArm, MakeData
// Bad input must end in InputError (the CLI's exit 2) or RunError; anything else -- another
// exception, a crash, a sanitizer report, a hang -- is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/arm.h"
#include "model/model.h"
#include "planners/planners.h"
#include "render/frames.h"
#include "settings/params.h"
#include "sys/errors.h"

namespace {

using namespace basereact;

std::filesystem::path WorkDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("basereact_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Runs `f`; expected failures are fine, anything else aborts (a finding).
template <typename F>
void Expect(const char* what, F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const RunError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s threw an unexpected %s: %s\n", what, typeid(e).name(), e.what());
    std::abort();
  }
}

void ScenarioFile(const std::string& text) {
  const std::filesystem::path file = WorkDir() / "fuzz.toml";
  std::ofstream(file, std::ios::binary) << text;
  Expect("scenario", [&] { PrepareRun(LoadScenario(file.string())); });
}

void Options(const std::string& text) {
  std::vector<std::string> lines = Lines(text);
  if (lines.size() > 16) lines.resize(16);
  for (const std::string& line : lines) {
    Expect("--sweep", [&] { ParseSweepAxis(line); });
    Expect("--size", [&] {
      int w = 0, h = 0;
      ParseImageSize(line, &w, &h);
    });
    SplitList(line);
  }
  static const std::string example =
      (std::filesystem::path(BASEREACT_DATA_DIR) / "scenarios" / "example1.toml").string();
  Expect("--set", [&] { PrepareRun(LoadScenario(example, lines)); });
}

void Mjcf(const std::string& xml) {
  Expect("mjcf", [&] {
    ModelPtr m = LoadModelFromString(xml);
    ArmIndex arm = IndexArm(m.get());
    DataPtr d = MakeData(m.get());
    (void)arm;
  });
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  InstallMujocoHandlers();
  RegisterBuiltinPlanners();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 64 * 1024) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      ScenarioFile(rest);
      break;
    case 1:
      Options(rest);
      break;
    default:
      Mjcf(rest);
      break;
  }
  TakeMujocoWarningText();
  return 0;
}
