#include "sim/mujoco_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lagr::sim {
namespace {

TEST(MujocoEnvTest, CompileErrorIsAnExceptionNotExit) {
  try {
    MujocoEnv::FromXml(
        "<mujoco><worldbody><geom type=\"sphere\" size=\"-1\" bogus=\"1\"/></worldbody></mujoco>");
    FAIL() << "expected MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("could not compile"), std::string::npos) << e.what();
  }
}

TEST(MujocoEnvTest, WarningWhileSteppingIsAnError) {
  auto env = MujocoEnv::FromXml(
      "<mujoco><worldbody><body><freejoint/><geom type=\"sphere\" size=\"0.1\"/></body>"
      "</worldbody></mujoco>");
  env->Step();
  env->data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(env->Step(), MujocoError);
}

TEST(MujocoEnvTest, StepsTwoCopiesIdentically) {
  const char* xml =
      "<mujoco><worldbody><geom type=\"plane\" size=\"5 5 0.1\"/><body pos=\"0 0 1\"><freejoint/>"
      "<geom type=\"box\" size=\"0.1 0.2 0.3\"/></body></worldbody></mujoco>";
  auto a = MujocoEnv::FromXml(xml), b = MujocoEnv::FromXml(xml);
  a->data()->qvel[3] = b->data()->qvel[3] = 2.0;
  for (int i = 0; i < 2000; ++i) a->Step(), b->Step();
  for (int i = 0; i < a->model()->nq; ++i) EXPECT_EQ(a->data()->qpos[i], b->data()->qpos[i]);
}

TEST(MujocoEnvTest, UnknownNameIsAnError) {
  auto env = MujocoEnv::FromXml("<mujoco><worldbody/></mujoco>");
  EXPECT_THROW(env->Id(mjOBJ_BODY, "nope"), MujocoError);
}

}  // namespace
}  // namespace lagr::sim
