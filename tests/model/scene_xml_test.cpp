#include "formsim/model/scene_xml.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/io/palette_loader.hpp"
#include "formsim/mujoco/quadrotor_team.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class SceneXmlTest : public testing::MujocoTest {};

SceneOptions ThreeVehicles() {
  SceneOptions o;
  o.initial_positions_ne_m.resize(3, 2);
  o.initial_positions_ne_m << 1.0, 1.2, 1.2, 2.0, -1.1, 2.6;  // report eq. 27
  o.palette = LoadPalette(ModelsDir());
  return o;
}

TEST_F(SceneXmlTest, GeneratedTeamCompilesAndSteps) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    const SceneOptions o = ThreeVehicles();
    const MjModelPtr m = CompileMjcf(BuildSceneXml(a, o));
    const MjDataPtr d = MakeMjData(*m);
    EXPECT_EQ(m->nu, 12) << name;
    EXPECT_EQ(m->na, 12) << name;
    EXPECT_EQ(m->vis.global.offwidth, 1920);
    EXPECT_EQ(m->vis.global.offheight, 1080);
    for (const char* cam : {kTopCameraName, kChaseCameraName}) {
      EXPECT_GE(mj_name2id(m.get(), mjOBJ_CAMERA, cam), 0) << cam;
    }
    for (int i = 0; i < 3; ++i) {
      const int body = mj_name2id(m.get(), mjOBJ_BODY, VehicleBodyName(i).c_str());
      ASSERT_GE(body, 0);
      EXPECT_DOUBLE_EQ(m->body_mass[body], a.mass_kg);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_DOUBLE_EQ(m->body_inertia[3 * body + axis], a.inertia_diag_kg_m2[axis]);
        EXPECT_DOUBLE_EQ(m->body_ipos[3 * body + axis], 0.0);
      }
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, RotorSiteName(i, k).c_str()), 0);
        const int u = mj_name2id(m.get(), mjOBJ_ACTUATOR, MotorActuatorName(i, k).c_str());
        ASSERT_GE(u, 0);
        EXPECT_DOUBLE_EQ(m->actuator_dynprm[u * mjNDYN], a.motor_time_constant_s);
        EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * u + 1], a.max_thrust_per_rotor_n());
      }
    }
    // Vehicle 2 of the report sits at N = 1.2, E = 2.0: MuJoCo x = East, y = North.
    const int body2 = mj_name2id(m.get(), mjOBJ_BODY, "quad_2");
    EXPECT_DOUBLE_EQ(m->body_pos[3 * body2 + 0], 2.0);
    EXPECT_DOUBLE_EQ(m->body_pos[3 * body2 + 1], 1.2);
    // Resting on the ground with the motors off: two seconds without a warning (the fixture
    // checks).
    for (int s = 0; s < 1000; ++s) mj_step(m.get(), d.get());
    EXPECT_EQ(NewMujocoWarnings(*d, nullptr), "");
    // MuJoCo's soft contact lets the hull sink about 0.1 mm (observed 0.108 mm); allow 1 mm.
    EXPECT_NEAR(d->qpos[2], RestingHeightM(a), 1e-3) << name;
  }
}

TEST_F(SceneXmlTest, TopCameraLooksDownWithNorthUp) {
  const MjModelPtr m = CompileMjcf(BuildSceneXml(Airframe(), ThreeVehicles()));
  const MjDataPtr d = MakeMjData(*m);
  mj_forward(m.get(), d.get());
  const int cam = mj_name2id(m.get(), mjOBJ_CAMERA, kTopCameraName);
  const mjtNum* R = d->cam_xmat + 9 * cam;  // columns: image right, image up, -view direction
  EXPECT_DOUBLE_EQ(R[0], 1.0);              // image right = world x = East
  EXPECT_DOUBLE_EQ(R[4], 1.0);              // image up = world y = North
  EXPECT_DOUBLE_EQ(R[8], 1.0);              // looks along -z
}

TEST_F(SceneXmlTest, VehicleCollisionsOnlyWhenAsked) {
  const Airframe a;
  for (bool collide : {false, true}) {
    SceneOptions o;
    o.initial_positions_ne_m.resize(2, 2);
    // Rotor discs overlap: hubs closer than the rotor-tip diameter.
    o.initial_positions_ne_m << 0.0, 0.0, 0.0, 0.9 * a.span_m();
    o.vehicle_collisions = collide;
    const MjModelPtr m = CompileMjcf(BuildSceneXml(a, o));
    const MjDataPtr d = MakeMjData(*m);
    mj_forward(m.get(), d.get());
    int ground = 0;
    int between = 0;
    const int ground_geom = mj_name2id(m.get(), mjOBJ_GEOM, kGroundGeomName);
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& k = d->contact[c];
      if (k.geom1 == ground_geom || k.geom2 == ground_geom) {
        ++ground;
      } else {
        ++between;
      }
    }
    EXPECT_GT(ground, 0) << "vehicles always rest on the ground";
    EXPECT_EQ(between > 0, collide) << "collide = " << collide;
  }
}

bool CanCollide(const mjModel& m, int geom) {
  return (m.geom_contype[geom] | m.geom_conaffinity[geom]) != 0;
}

// Visual geoms never collide, and each airframe collides through at most two primitives
// (ground contact always, the envelope only with vehicle collisions), for every airframe.
TEST_F(SceneXmlTest, EachAirframeCollidesThroughAtMostTwoGeomsAndVisualGeomsNever) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    for (bool collide : {false, true}) {
      SceneOptions o = ThreeVehicles();
      o.vehicle_collisions = collide;
      const MjModelPtr m = CompileMjcf(BuildSceneXml(a, o));
      const std::string what = name + (collide ? " with" : " without") + " vehicle collisions";
      // MuJoCo tests the predefined pairs only: one per pair of geoms whose bits allow contact.
      EXPECT_EQ(m->opt.collision, mjCOL_PAIR) << what;
      EXPECT_EQ(m->npair, collide ? 3 + 3 : 3) << what << ": 3 ground pairs (+ 3 vehicle pairs)";
      for (int p = 0; p < m->npair; ++p) {
        const int g1 = m->pair_geom1[p], g2 = m->pair_geom2[p];
        EXPECT_TRUE((m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
                    (m->geom_contype[g2] & m->geom_conaffinity[g1]))
            << what << ": pair " << mj_id2name(m.get(), mjOBJ_GEOM, g1) << ", "
            << mj_id2name(m.get(), mjOBJ_GEOM, g2) << " against the bitmasks";
      }
      for (int i = 0; i < 3; ++i) {
        const int body = mj_name2id(m.get(), mjOBJ_BODY, VehicleBodyName(i).c_str());
        int colliding = 0, visual = 0;
        for (int g = 0; g < m->ngeom; ++g) {
          if (m->geom_bodyid[g] != body) continue;
          if (m->geom_group[g] == kVisualGeomGroup) {
            ++visual;
            EXPECT_FALSE(CanCollide(*m, g)) << what << ": visual geom " << mj_id2name(m.get(), mjOBJ_GEOM, g);
          } else {
            EXPECT_EQ(m->geom_group[g], kCollisionGeomGroup) << what;
          }
          if (CanCollide(*m, g)) ++colliding;
        }
        EXPECT_EQ(visual, 9) << what << ": hull, four arms, four discs";
        EXPECT_EQ(colliding, collide ? 2 : 1) << what << ", vehicle " << i + 1;
        const int ground_contact = mj_name2id(
            m.get(), mjOBJ_GEOM, (VehicleBodyName(i) + kGroundContactGeomSuffix).c_str());
        ASSERT_GE(ground_contact, 0);
        EXPECT_TRUE(CanCollide(*m, ground_contact)) << what << ": the ground contact always";
        // The airframe's mass and inertia are the <inertial>'s, whatever geoms the body holds.
        EXPECT_DOUBLE_EQ(m->body_mass[body], a.mass_kg) << what;
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_DOUBLE_EQ(m->body_inertia[3 * body + axis], a.inertia_diag_kg_m2[axis]) << what;
        }
      }
    }
  }
}

// The envelope (an upright cylinder on the body's z axis) holds every rotor disc (cylinders of
// radius r and half height h at (x, y, z) in the body): sqrt(x^2 + y^2) + r <= R and
// |z - z_c| + h <= H, and the hull's box likewise (its corners at the half-diagonal).
TEST_F(SceneXmlTest, TheEnvelopeEnclosesEveryRotorDiscAndTheHull) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    SceneOptions o = ThreeVehicles();
    o.vehicle_collisions = true;
    const MjModelPtr m = CompileMjcf(BuildSceneXml(a, o));
    const int e = mj_name2id(m.get(), mjOBJ_GEOM, (VehicleBodyName(0) + kEnvelopeGeomSuffix).c_str());
    ASSERT_GE(e, 0) << name;
    EXPECT_EQ(m->geom_type[e], mjGEOM_CYLINDER);
    const mjtNum* ep = m->geom_pos + 3 * e;
    EXPECT_EQ(ep[0], 0.0);
    EXPECT_EQ(ep[1], 0.0);
    const double R = m->geom_size[3 * e], H = m->geom_size[3 * e + 1];
    // The envelope is as wide as the airframe, no wider: it is the span that vehicles keep apart.
    EXPECT_DOUBLE_EQ(2.0 * R, a.span_m()) << name;
    const double tol = 1e-12;  // rounding of the positions MuJoCo stores
    for (int k = 0; k < 4; ++k) {
      const std::string disc = VehicleBodyName(0) + "_prop_" + std::to_string(k + 1);
      const int g = mj_name2id(m.get(), mjOBJ_GEOM, disc.c_str());
      ASSERT_GE(g, 0) << disc;
      const mjtNum* p = m->geom_pos + 3 * g;
      const double r = m->geom_size[3 * g], h = m->geom_size[3 * g + 1];
      EXPECT_LE(std::hypot(p[0], p[1]) + r, R + tol) << name << " " << disc;
      EXPECT_LE(std::abs(p[2] - ep[2]) + h, H + tol) << name << " " << disc;
    }
    const int hull = mj_name2id(m.get(), mjOBJ_GEOM, (VehicleBodyName(0) + "_hull").c_str());
    const mjtNum* hs = m->geom_size + 3 * hull;
    EXPECT_LE(std::hypot(hs[0], hs[1]), R) << name;
    EXPECT_LE(std::abs(m->geom_pos[3 * hull + 2] - ep[2]) + hs[2], H + tol) << name;
  }
}

TEST_F(SceneXmlTest, MocapVehiclesAndGhostsForRenderers) {
  SceneOptions o = ThreeVehicles();
  o.vehicle_kind = VehicleBodyKind::kMocap;
  o.ghost_count = 3;
  o.initial_altitude_m = 4.0;
  const MjModelPtr m = CompileMjcf(BuildSceneXml(Airframe(), o));
  EXPECT_EQ(m->nu, 0);
  EXPECT_EQ(m->nq, 0);
  EXPECT_EQ(m->nmocap, 6);
  for (int i = 0; i < 3; ++i) {
    for (const std::string& name : {VehicleBodyName(i), GhostBodyName(i)}) {
      const int body = mj_name2id(m.get(), mjOBJ_BODY, name.c_str());
      ASSERT_GE(body, 0) << name;
      EXPECT_GE(m->body_mocapid[body], 0) << name;
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;  // the ground
    EXPECT_EQ(m->geom_contype[g], 0);
    EXPECT_EQ(m->geom_conaffinity[g], 0);
  }
  const int ghost = mj_name2id(m.get(), mjOBJ_GEOM, "ghost_1_hull");
  EXPECT_FLOAT_EQ(m->geom_rgba[4 * ghost + 3], 0.3f);
}

TEST(SceneOptionsTest, RejectsBadOptionsByName) {
  SceneOptions o;
  o.timestep_s = 0.0;
  EXPECT_THROW(BuildSceneXml(Airframe(), o), std::invalid_argument);
  o = SceneOptions();
  o.initial_positions_ne_m.resize(0, 2);
  EXPECT_THROW(BuildSceneXml(Airframe(), o), std::invalid_argument);
  EXPECT_THROW(ParseHexColour("#12345"), std::invalid_argument);
  EXPECT_TRUE(ParseHexColour("#ff8000").isApprox(Eigen::Vector3d(1.0, 128.0 / 255.0, 0.0)));
  EXPECT_EQ(LoadPalette(ModelsDir()).size(), 12u);
}

}  // namespace
}  // namespace formsim
