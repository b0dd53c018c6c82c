// The control: compiled as a file of the sim room (with basereact_sim's usage requirements alone),
// the rooms below it are reachable: realism, model, settings, sys (docs/layout.md). Built only by
// tests/layering/probe.sh (LayeringEnforcedByBuild).
#include "model/arm.h"
#include "realism/sensors.h"
#include "settings/settings.h"
#include "sim/runner.h"
#include "sys/errors.h"
