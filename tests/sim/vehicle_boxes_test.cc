// The vehicle's body boxes (scenarios::VehicleBodyBoxes) are the geoms MuJoCo collides with.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scenarios/scenario.h"
#include "sim/lagr_model.h"
#include "sim/mujoco_env.h"

namespace lagr::sim {
namespace {

scenes::Scene FlatScene() {
  scenes::Scene s;
  s.locale_id = "flat";
  auto& g = s.ground;
  g.x0 = -2, g.y0 = -2, g.cell = 0.5;
  g.nx = 9, g.ny = 9;
  g.z.assign(81, 0.0f);
  g.ground_class.assign(81, 0);
  g.region_class.assign(81, scenes::HeightField::kNoRegion);
  return s;
}

// The geom `name`'s box in the chassis frame V, from the compiled model (a box geom on the
// chassis body, axis-aligned with it).
core::Box GeomBox(const MujocoEnv& env, const std::string& name) {
  const mjModel* m = env.model();
  const int g = env.Id(mjOBJ_GEOM, name);
  EXPECT_EQ(m->geom_type[g], mjGEOM_BOX) << name;
  EXPECT_EQ(m->geom_bodyid[g], env.Id(mjOBJ_BODY, names::kChassis)) << name;
  EXPECT_DOUBLE_EQ(m->geom_quat[4 * g], 1.0) << name;
  core::Box b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = m->geom_pos[3 * g + k] - m->geom_size[3 * g + k];
    b.hi[k] = m->geom_pos[3 * g + k] + m->geom_size[3 * g + k];
  }
  return b;
}

void ExpectSameBox(const core::Box& a, const core::Box& b, const char* what) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.lo[k], b.lo[k], 1e-9) << what << " lo[" << k << "]";
    EXPECT_NEAR(a.hi[k], b.hi[k], 1e-9) << what << " hi[" << k << "]";
  }
}

TEST(VehicleBoxesTest, BodyAndBumperAreTheMujocoGeoms) {
  scenarios::Scenario sc;
  // An unusual vehicle, so a box that ignores a field shows.
  sc.vehicle.chassis_front_x_m = 0.25;
  sc.vehicle.chassis_rear_x_m = -0.9;
  sc.vehicle.chassis_width_m = 0.5;
  sc.vehicle.chassis_z_m = {0.2, 0.7};
  sc.vehicle.bumper_front_x_m = 0.5;
  sc.vehicle.bumper_depth_m = 0.08;
  sc.vehicle.bumper_width_m = 0.58;
  sc.vehicle.bumper_z_m = {0.12, 0.4};
  const auto env = MujocoEnv::FromXml(BuildMjcf(sc, FlatScene(), StartPose{}));
  const auto boxes = scenarios::VehicleBodyBoxes(sc.vehicle);
  EXPECT_STREQ(boxes[0].name, "body box");
  EXPECT_STREQ(boxes[1].name, "bumper");
  ExpectSameBox(boxes[0].box, GeomBox(*env, names::kBodyBox), "body box");
  ExpectSameBox(boxes[1].box, GeomBox(*env, names::kBumper), "bumper");
  // The wheels' boxes bound the wheel spheres at rest: centred on the axle at the track.
  const mjModel* m = env->model();
  const int wheel = env->Id(mjOBJ_GEOM, names::kWheel[0]);
  EXPECT_NEAR(m->geom_size[3 * wheel], boxes[2].box.hi[0], 1e-9);
  EXPECT_NEAR(m->body_pos[3 * env->Id(mjOBJ_BODY, names::kAxle[0]) + 1],
              0.5 * (boxes[2].box.lo[1] + boxes[2].box.hi[1]), 1e-9);
  EXPECT_NEAR(m->body_pos[3 * env->Id(mjOBJ_BODY, names::kAxle[1]) + 1],
              0.5 * (boxes[3].box.lo[1] + boxes[3].box.hi[1]), 1e-9);
  EXPECT_STREQ(boxes[2].name, "left wheel");
  EXPECT_STREQ(boxes[3].name, "right wheel");
}

TEST(VehicleBoxesTest, BoxesContainTheirCentresAndRaysHitThem) {
  const scenarios::VehicleSpec v;
  for (const auto& nb : scenarios::VehicleBodyBoxes(v)) {
    const core::Box& b = nb.box;
    const core::Vec3 c = {0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]),
                          0.5 * (b.lo[2] + b.hi[2])};
    EXPECT_TRUE(b.Contains(c)) << nb.name;
    EXPECT_FALSE(b.Contains({c[0], c[1], b.hi[2] + 0.01})) << nb.name;
    // From 1 m above, straight down: enters at the top face.
    EXPECT_NEAR(core::RayBoxEntry(b, {c[0], c[1], b.hi[2] + 1.0}, {0, 0, -1}), 1.0, 1e-12)
        << nb.name;
    EXPECT_TRUE(std::isinf(core::RayBoxEntry(b, {c[0], c[1], b.hi[2] + 1.0}, {0, 0, 1})))
        << nb.name;
  }
}

}  // namespace
}  // namespace lagr::sim
