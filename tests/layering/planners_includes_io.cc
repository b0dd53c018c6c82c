// An include that goes up: compiled as a file of the planners room (with basereact_planners'
// usage requirements alone), it must fail: planners do not use io, which reads scenarios
// (docs/layout.md). Built only by tests/layering/probe.sh (LayeringEnforcedByBuild).
#include "io/scenario.h"
