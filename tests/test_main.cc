// The test binary's main: the built-in strategies registered first, as Main registers them for
// the command line (planners/planners.h), then GoogleTest.
#include <gtest/gtest.h>

#include "planners/planners.h"

int main(int argc, char** argv) {
  basereact::RegisterBuiltinPlanners();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
