// tests/test_train.cpp: the train model (core/train/), its static equilibrium and its
// file. expected values are derived from the parameters (verification/train_checks.cpp)
// or by hand here; none is read from the code under test.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <filesystem>
#include <set>

#include "railquake_config.h"
#include "core/static_equilibrium.h"
#include "core/train/relief_damper.h"
#include "core/train/train_modes.h"
#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/io/train_file.h"
#include "verification/train_checks.h"

namespace rq::train {
namespace {

using verification::ShinkansenCar;
using verification::ShinkansenTrain;

std::string DataFile(const char* name = "shinkansen_car.json") {
  return (std::filesystem::path(RAILQUAKE_SOURCE_DIR) / "data" / "trains" / name)
      .string();
}

void ExpectChecks(const verification::Checks& checks) {
  for (const auto& c : checks) {
    std::printf("  %-62s %14.8g  expected %14.8g %s\n", c.name.c_str(), c.computed, c.expected,
                c.unit.c_str());
    EXPECT_TRUE(c.Passed()) << c.name << ": computed " << c.computed << ", expected "
                            << c.expected << " (" << c.reference << "), error " << c.Error()
                            << " > " << c.limit;
  }
}

// the message of the InputError `f` throws ("" when it throws none).
template <class F>
std::string InputMessage(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Train, DofLayoutAndNames) {
  const Train t = BuildTrain(ShinkansenTrain(2));
  ASSERT_EQ(t.n_dof, 62);
  ASSERT_EQ(t.dof_names.size(), 62u);
  EXPECT_EQ(t.dof_names[0], "car1.body.y");
  EXPECT_EQ(t.dof_names[4], "car1.body.yaw");
  EXPECT_EQ(t.dof_names[12], "car1.truck2.roll");
  EXPECT_EQ(t.dof_names[23 + 3], "car1.ws3.yaw");
  EXPECT_EQ(t.dof_names[31 + 15], "car2.ws1.y");
  EXPECT_EQ(t.dof_names[61], "car2.ws4.yaw");
  ASSERT_EQ(t.wheelsets.size(), 8u);
  // car 1 centre at -12.5 m; axles at -12.5 +- 8.75 +- 1.25
  const double x[8] = {-2.5, -5.0, -20.0, -22.5, -27.5, -30.0, -45.0, -47.5};
  for (int w = 0; w < 8; ++w) {
    EXPECT_NEAR(t.wheelsets[w].x_rel_front_m, x[w], 1e-12) << w;
    EXPECT_EQ(t.wheelsets[w].car, w / 4);
    EXPECT_EQ(t.wheelsets[w].axle, w % 4);
  }
  EXPECT_EQ(t.wheelsets[6].dof[0], 31 + 23);
  EXPECT_EQ(t.wheelsets[6].dof[3], 31 + 26);
  EXPECT_DOUBLE_EQ(t.wheelsets[0].radius_m, 0.455);
  EXPECT_DOUBLE_EQ(t.wheelsets[0].contact_half_span_m, 0.75);
  EXPECT_EQ(t.cars[1].body_dof[2], 33);
  // gravity: -m g on z only; its sum is the weight
  EXPECT_NEAR(-t.gravity.sum(), t.total_mass_kg * kGravity_m_s2, 1e-6);
  EXPECT_DOUBLE_EQ(t.gravity[0], 0.0);
  // 2 cars, 4 trucks, each with 2 stoppers (left, right), 2 bump stops, 2 relief yaw dampers
  EXPECT_EQ(t.force_terms.size(), 24u);
}

TEST(Train, MassPositiveDefiniteStiffnessSemiDefinite) {
  const Train t = BuildTrain(ShinkansenTrain(3));
  const Matrix m = Matrix(t.mass), k = Matrix(t.stiffness);
  EXPECT_EQ((m - m.transpose()).norm(), 0.0);
  Eigen::SelfAdjointEigenSolver<Matrix> em(m), ek(k);
  EXPECT_GT(em.eigenvalues().minCoeff(), 0.0);
  // round-off of K's zero modes: a few eps of its largest eigenvalue
  EXPECT_GT(ek.eigenvalues().minCoeff(), -1e-12 * ek.eigenvalues().maxCoeff());
}

TEST(Train, ClosedFormFrequencies) { ExpectChecks(verification::TrainModeChecks()); }
// zero modes of the free train: the primary springs hold every wheelset to its truck
// (y, z, roll, yaw), so only motions of the whole remain: y and z translation, roll about
// the rail-level x axis (each body y = -phi z_cg) and yaw (y = psi x_cg). there is no rigid
// pitch: x is locked, and the longitudinal springs at heights other than the bodies' CGs
// resist a common pitch. hence 4 per car; a coupler at one point of the centre line does
// not resist a car's roll about the coupler axis nor its yaw about the coupler, so n cars
// have 2 + n + n zero modes unless the coupler has roll and yaw stiffness (then 4).
TEST(Train, RigidBodyModes) { ExpectChecks(verification::TrainRigidBodyChecks()); }
TEST(Train, StaticEquilibrium) { ExpectChecks(verification::TrainStaticChecks()); }
TEST(Train, NonlinearElements) { ExpectChecks(verification::TrainNonlinearChecks()); }

TEST(Train, FreeTrainModesByShiftInvert) {
  // a free car: Spectra with a negative shift finds the 4 zero modes; its elastic modes
  // agree with the dense generalized solver (a different algorithm)
  const Train t = BuildTrain(ShinkansenTrain(1));
  const TrainModes tm = SolveTrainModes(t, 12, -1.0);
  EXPECT_EQ(tm.n_rigid_body, 4);
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(Matrix(t.stiffness), Matrix(t.mass),
                                                      Eigen::EigenvaluesOnly);
  const Vector f = tm.modes.frequency_hz();
  std::printf("  free car, lowest modes (Hz):");
  for (int i = 0; i < f.size(); ++i) std::printf(" %.4g", f[i]);
  std::printf("\n");
  for (int i = 4; i < 12; ++i)
    EXPECT_NEAR(tm.modes.omega_squared[i], es.eigenvalues()[i], 1e-8 * es.eigenvalues()[i]) << i;
  // reduction (11): the modal system carries every nonlinear element, gravity and its
  // geometric stiffness (two terms)
  const SecondOrderSystem red = ReduceTrain(t, tm.modes, true);
  EXPECT_TRUE(red.is_modal());
  EXPECT_EQ(red.size(), 12);
  EXPECT_EQ(red.force_terms().size(), t.force_terms.size() + 2);
  EXPECT_EQ(ReduceTrain(t, tm.modes, false).force_terms().size(), t.force_terms.size());
  EXPECT_THROW(SolveTrainModes(t, 12, 0.0), InputError);
}

TEST(Train, CarModesNamed) {
  const CarParameters car = ShinkansenCar();
  WheelSupport springs;
  springs.vertical_N_per_m = 1e9;
  springs.lateral_N_per_m = 5e7;
  WheelSupport fixed;
  fixed.fixed = true;
  const auto on_springs = CarModes(car, springs), held = CarModes(car, fixed);
  ASSERT_EQ(on_springs.size(), 31u);
  ASSERT_EQ(held.size(), 15u);
  std::printf("  car modes, wheelsets held (mode, Hz, zeta, roll centre above rail m):\n");
  for (const CarMode& m : held)
    std::printf("    %-26s %8.3f %6.3f %6.2f\n", m.name.c_str(), m.frequency_hz, m.damping_ratio,
                m.roll_centre_height_m);
  // the five body modes come first and are each named once
  std::set<std::string> names;
  for (int i = 0; i < 5; ++i) names.insert(held[i].name);
  EXPECT_EQ(names.size(), 5u);
  for (const char* n : {"body bounce", "body pitch", "body yaw"}) EXPECT_TRUE(names.count(n)) << n;
  // the bounce of body on trucks on held wheelsets is a 2-DOF chain (body, 2 trucks
  // moving together): m_b m_t' w^4 - (k_s (m_b + m_t') + k_p' m_b) w^2 + k_s k_p' = 0 with
  // k_s = 4 k_sz, m_t' = 2 m_t, k_p' = 8 k_pz; its lower root is the body bounce
  const double ks = 4 * car.secondary.stiffness_z_N_per_m, kp = 8 * car.primary.stiffness_z_N_per_m;
  const double mb = car.body.mass_kg, mt = 2 * car.truck.mass_kg;
  const double bq = ks * (mb + mt) + kp * mb, disc = std::sqrt(bq * bq - 4 * mb * mt * ks * kp);
  const double f_bounce = std::sqrt((bq - disc) / (2 * mb * mt)) / (2 * M_PI);
  for (const CarMode& m : held)
    if (m.name == "body bounce") {
      EXPECT_NEAR(m.frequency_hz, f_bounce, 1e-9 * f_bounce);
    }
  EXPECT_THROW(CarModes(car, WheelSupport()), InputError);
}

TEST(Train, StaticSolverNamesTheFreeDof) {
  // the free train under gravity: nothing holds it vertically
  const Train t = BuildTrain(ShinkansenTrain(1));
  StaticOptions o;
  o.dof_label = [&t](int i) { return t.dof_names[i]; };
  try {
    SolveStaticEquilibrium(MakeTrainSystem(t, true), o);
    ADD_FAILURE() << "no failure";
  } catch (const StepFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("singular"), std::string::npos) << what;
    EXPECT_NE(what.find("car1."), std::string::npos) << what;
    EXPECT_NE(what.find("iteration"), std::string::npos) << what;
  }
}

TEST(Train, StopperSwitchesAtItsGap) {
  const Train t = BuildTrain(ShinkansenTrain(1));
  const double gap = ShinkansenCar().secondary.lateral_stopper.gap_m;
  for (size_t i = 0; i < t.nonlinear.size(); ++i) {
    if (t.nonlinear[i].name != "car1.truck1.lateral_stopper.left") continue;
    Vector q = Vector::Zero(t.n_dof);
    double s_before = 0, s_after = 0;
    q[kY] = gap - 1e-6;
    t.force_terms[i]->Switches(0, q, q * 0, &s_before);
    q[kY] = gap + 1e-6;
    t.force_terms[i]->Switches(0, q, q * 0, &s_after);
    EXPECT_LT(s_before, 0.0);
    EXPECT_GT(s_after, 0.0);
    return;
  }
  ADD_FAILURE() << "stopper not found";
}

TEST(Train, ReliefDamperRefusesBadParameters) {
  DeformationMap g;
  g.size = 1;
  g.index = {0};
  g.weight = {1.0};
  EXPECT_EQ(InputMessage([&] { ReliefDamperTerm("yd", g, 0.0, 1e4, 0.0); }),
            "yd: expected damping c1 > 0 N s/m, got 0");
  EXPECT_EQ(InputMessage([&] { ReliefDamperTerm("yd", g, 1e5, -1.0, 0.0); }),
            "yd: expected relief force > 0 N, got -1");
  const ReliefDamperTerm t("yd", g, 2e5, 1e4, 1e4);
  EXPECT_DOUBLE_EQ(t.relief_velocity_m_s(), 0.05);
  EXPECT_DOUBLE_EQ(t.DamperForce(-0.15), -(1e4 + 1e4 * 0.1));
}

TEST(TrainFile, ReadsTheShinkansenCar) {
  const TrainParameters p = ReadTrainFile(DataFile());
  ASSERT_EQ(p.cars.size(), 1u);
  const CarParameters want = ShinkansenCar(), &got = p.cars[0];
  EXPECT_NEAR(p.speed_m_s, 200.0 / 3.6, 1e-12);
  EXPECT_EQ(got.body.mass_kg, want.body.mass_kg);
  EXPECT_EQ(got.body.roll_inertia_kg_m2, want.body.roll_inertia_kg_m2);
  EXPECT_EQ(got.truck.yaw_inertia_kg_m2, want.truck.yaw_inertia_kg_m2);
  EXPECT_EQ(got.wheelset.cg_height_m, 0.455);
  EXPECT_EQ(got.contact_half_span_m, 0.75);
  EXPECT_EQ(got.primary.stiffness_x_N_per_m, want.primary.stiffness_x_N_per_m);
  EXPECT_EQ(got.secondary.stiffness_y_N_per_m, want.secondary.stiffness_y_N_per_m);
  EXPECT_EQ(got.secondary.yaw_damper.relief_force_N, want.secondary.yaw_damper.relief_force_N);
  EXPECT_TRUE(got.secondary.lateral_stopper.enabled);
  EXPECT_EQ(got.secondary.lateral_stopper_height_m, want.secondary.lateral_stopper_height_m);
  EXPECT_EQ(got.secondary.bump_stop.gap_m, want.secondary.bump_stop.gap_m);
  EXPECT_EQ(p.coupler.stiffness_y_N_per_m, 1e7);
  EXPECT_TRUE(p.gravity_overturning);
  EXPECT_EQ(got.body.cg_height_m, want.body.cg_height_m);
  EXPECT_EQ(got.truck.cg_height_m, want.truck.cg_height_m);
  EXPECT_EQ(got.primary.stiffness_z_N_per_m, want.primary.stiffness_z_N_per_m);
  EXPECT_EQ(got.secondary.lateral_half_span_m, want.secondary.lateral_half_span_m);
  EXPECT_EQ(got.secondary.stiffness_x_N_per_m, want.secondary.stiffness_x_N_per_m);
  EXPECT_EQ(got.secondary.anti_roll_N_m_per_rad, want.secondary.anti_roll_N_m_per_rad);
  EXPECT_EQ(got.secondary.lateral_damper_height_m, want.secondary.lateral_damper_height_m);
  EXPECT_EQ(got.secondary.lateral_stopper.gap_m, want.secondary.lateral_stopper.gap_m);
}

TEST(TrainFile, ReadsTheSoftRollCar) {
  // the comparison preset: the car before issue 11, number for number
  const TrainParameters p = ReadTrainFile(DataFile("shinkansen_car_soft_roll.json"));
  ASSERT_EQ(p.cars.size(), 1u);
  const CarParameters want = verification::ShinkansenSoftRollCar(), &got = p.cars[0];
  EXPECT_EQ(got.name, want.name);
  EXPECT_EQ(got.body.cg_height_m, want.body.cg_height_m);
  EXPECT_EQ(got.truck.cg_height_m, want.truck.cg_height_m);
  EXPECT_EQ(got.primary.stiffness_z_N_per_m, want.primary.stiffness_z_N_per_m);
  EXPECT_EQ(got.secondary.lateral_half_span_m, want.secondary.lateral_half_span_m);
  EXPECT_EQ(got.secondary.stiffness_x_N_per_m, want.secondary.stiffness_x_N_per_m);
  EXPECT_EQ(got.secondary.stiffness_y_N_per_m, want.secondary.stiffness_y_N_per_m);
  EXPECT_EQ(got.secondary.anti_roll_N_m_per_rad, 0.0);
  EXPECT_EQ(got.secondary.lateral_damper_height_m, want.secondary.lateral_damper_height_m);
  EXPECT_EQ(got.secondary.lateral_stopper.gap_m, want.secondary.lateral_stopper.gap_m);
  EXPECT_EQ(got.secondary.lateral_stopper_height_m, want.secondary.lateral_stopper_height_m);
}

TEST(TrainFile, GravityOverturningOption) {
  nlohmann::json j = ReadJsonFile(DataFile());
  j.erase("gravity_overturning");
  EXPECT_TRUE(ParseTrain(j, "t.json").gravity_overturning);  // default on
  j["gravity_overturning"] = false;
  EXPECT_FALSE(ParseTrain(j, "t.json").gravity_overturning);
  EXPECT_EQ(BuildTrain(ParseTrain(j, "t.json")).gravity_stiffness.nonZeros(), 0);
  j["gravity_overturning"] = 1;
  EXPECT_EQ(InputMessage([&] { ParseTrain(j, "t.json"); }),
            "t.json: /gravity_overturning: expected true or false, got 1");
}

TEST(TrainFile, RefusesWithThePath) {
  const nlohmann::json base = ReadJsonFile(DataFile());
  auto refuse = [&](auto edit) {
    nlohmann::json j = base;
    edit(j);
    return InputMessage([&] { ParseTrain(j, "t.json"); });
  };
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["cars"][0]["body"]["mas_kg"] = 1; }).substr(0, 40),
            "t.json: /cars/0/body/mas_kg: unknown key");
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["cars"][0]["wheel_radius_m"] = 4.55; }),
            "t.json: /cars/0/wheel_radius_m: expected a number in [0.1, 1], got 4.55");
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["speed_m_s"] = 55; }),
            "t.json: /speed_km_h: expected either speed_m_s or speed_km_h, not both, got 200");
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["cars"][0]["repeat"] = 0; }),
            "t.json: /cars/0/repeat: expected an integer in [1, 100], got 0");
  EXPECT_EQ(refuse([](nlohmann::json& j) {
              j["cars"][0]["repeat"] = 2;
              j.erase("coupler");
            }),
            "t.json: /coupler: expected a coupler object for a train of more than one car, got "
            "nothing (missing)");
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["cars"][0]["wheelset"]["cg_height_m"] = 0.4; })
                .substr(0, 50),
            "t.json: /cars/0/wheelset/cg_height_m: unknown key;");
  EXPECT_EQ(refuse([](nlohmann::json& j) {
              j["cars"][0]["secondary"]["yaw_damper"]["post_relief_damping_N_s_per_m"] = 3e5;
            }),
            "t.json: /cars/0/secondary/yaw_damper/post_relief_damping_N_s_per_m: expected a "
            "number in [0, 250000], got 300000.0");
  EXPECT_EQ(refuse([](nlohmann::json& j) { j["cars"][0]["truck_half_distance_m"] = 1.0; }),
            "t.json: /cars/0/truck_half_distance_m: expected more than wheelbase_half_m, got 1.0");
  // a repeated car
  nlohmann::json j = base;
  j["cars"][0]["repeat"] = 3;
  EXPECT_EQ(ParseTrain(j, "t.json").cars.size(), 3u);
}

TEST(Train, BuildRefusesBadGeometry) {
  TrainParameters p = ShinkansenTrain(1);
  p.cars[0].length_m = 19.0;  // axles reach 2 (8.75 + 1.25) = 20 m
  EXPECT_NE(InputMessage([&] { BuildTrain(p); }).find("car1.length_m"), std::string::npos);
  p = ShinkansenTrain(1);
  p.cars[0].secondary.bump_stop.gap_m = 0.0;
  p.cars[0].secondary.bump_stop.enabled = true;
  EXPECT_EQ(BuildTrain(p).nonlinear.size(), 12u);  // a zero clearance is still open at rest
  EXPECT_EQ(InputMessage([] { BuildTrain(TrainParameters()); }),
            "train: expected at least one car, got 0");
}

}  // namespace
}  // namespace rq::train
