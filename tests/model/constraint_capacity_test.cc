// FitConstraintCapacity (model/model.h): a model whose geoms cannot collide gets constraint arrays
// sized to the rows it can make, a model that can collide or sets its own njmax keeps it, and a
// model that makes every row it is allowed simulates without a warning.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

#include "model/model.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

class ConstraintCapacityTest : public MujocoTest {};

// Three limited hinges with friction loss and a tendon with a limit, a joint equality, and
// contacts as `contact` says (geoms that collide with each other, or none).
std::string Chain(const std::string& size, bool contact) {
  const std::string geom =
      contact ? R"(contype="1" conaffinity="1")" : R"(contype="0" conaffinity="0")";
  std::string xml = "<mujoco>" + size + R"(
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1" )" +
                    geom + R"(/>
    <body name="a" pos="0 0 1">
      <joint name="j1" type="hinge" axis="0 1 0" limited="true" range="-0.1 0.1" frictionloss="0.5"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05" mass="1" )" +
                    geom + R"(/>
      <body name="b" pos="1 0 0">
        <joint name="j2" type="hinge" axis="0 1 0" limited="true" range="-0.1 0.1" frictionloss="0.5"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05" mass="1" )" +
                    geom + R"(/>
        <body name="c" pos="1 0 0">
          <joint name="j3" type="hinge" axis="0 1 0" limited="true" range="-0.1 0.1" frictionloss="0.5"/>
          <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05" mass="1" )" +
                    geom + R"(/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="t" limited="true" range="-0.05 0.05" frictionloss="0.2">
      <joint joint="j1" coef="1"/><joint joint="j3" coef="1"/>
    </fixed>
  </tendon>
  <equality><joint joint1="j1" joint2="j2"/></equality>
</mujoco>)";
  return xml;
}

TEST_F(ConstraintCapacityTest, AModelThatCannotCollideGetsItsBound) {
  ModelPtr m = LoadModelFromString(Chain("", false));
  const int bound = ConstraintRowsBound(m.get());
  EXPECT_EQ(bound, 3 + 3 + 2 + 6);  // nv + njnt + 2 ntendon + 6 neq
  EXPECT_EQ(m->njmax, 16);          // the floor
  // under gravity every limit, friction loss and the equality and tendon rows are made
  DataPtr d = MakeData(m.get());
  d->qpos[0] = 0.2;
  int most = 0;
  for (int i = 0; i < 500; ++i) {
    mj_step(m.get(), d.get());
    most = std::max(most, d->nefc);
  }
  EXPECT_GE(most, 8);
  EXPECT_LE(most, bound);
  EXPECT_EQ(d->warning[mjWARN_CNSTRFULL].number, 0);
}

TEST_F(ConstraintCapacityTest, AModelThatCanCollideOrSetsItsSizeKeepsIt) {
  EXPECT_EQ(ConstraintRowsBound(LoadModelFromString(Chain("", true)).get()), -1);
  EXPECT_EQ(LoadModelFromString(Chain("", true))->njmax, kMujocoDefaultNjmax);
  EXPECT_EQ(LoadModelFromString(Chain(R"(<size njmax="200"/>)", false))->njmax, 200);
  // colliding geoms with contacts disabled: bounded again
  ModelPtr off = LoadModelFromString(Chain(R"(<option><flag contact="disable"/></option>)", true));
  EXPECT_EQ(ConstraintRowsBound(off.get()), 14);
  EXPECT_EQ(off->njmax, 16);
}

TEST_F(ConstraintCapacityTest, TheShippedArmsNeedFewRows) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  EXPECT_LT(m->njmax, 50);
  EXPECT_GE(m->njmax, ConstraintRowsBound(m.get()));
}

}  // namespace
}  // namespace basereact
