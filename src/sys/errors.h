/// \file
/// Error kinds that the command line maps to exit statuses: the lowest layer's, thrown by every
/// layer above it.
#ifndef BASEREACT_SYS_ERRORS_H_
#define BASEREACT_SYS_ERRORS_H_

#include <stdexcept>
#include <string>

namespace basereact {

/// Bad input: unknown scenario, planner or key, malformed MJCF or scenario (exit status 2).
/// The message names the file (when there is one) and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run that started and failed: MuJoCo warning, NaN, planner failure (exit status 1).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace basereact

#endif  // BASEREACT_SYS_ERRORS_H_
