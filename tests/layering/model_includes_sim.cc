// An include that goes up: compiled as a file of the model room (with basereact_model's usage
// requirements alone), it must fail: the model room sits below sim (docs/layout.md). Built only
// by tests/layering/probe.sh (LayeringEnforcedByBuild).
#include "sim/runner.h"
