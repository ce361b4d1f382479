// rail and track lines (core/structure/rail_line.h, line_foundation.h) and the static
// correction (core/modal/static_correction.h): the verified figures of
// verification/rail_checks.h, printed and asserted, and the refused inputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/modal/modal_analysis.h"
#include "core/modal/static_correction.h"
#include "core/structure/assembly.h"
#include "core/structure/rail_line.h"
#include "core/verify.h"
#include "verification/rail_checks.h"

namespace rq {
namespace {

namespace st = structure;
using Eigen::Vector3d;

void ExpectAllRail(const verification::Checks& checks) {
  ASSERT_FALSE(checks.empty());
  for (const verification::Check& c : checks) {
    std::printf("%-80s computed %.6e expected %.6e %s | error %.2e limit %.2e (%s)\n",
                c.name.c_str(), c.computed, c.expected, c.unit.c_str(), c.Error(), c.limit,
                c.absolute ? "absolute" : "relative");
    EXPECT_TRUE(c.Passed()) << c.name << ": computed " << c.computed << ", expected " << c.expected
                            << ", error " << c.Error() << " > limit " << c.limit << " ("
                            << c.reference << ")";
  }
}

TEST(RailFoundation, PointLoadsFollowHetenyiAndTheRollTorqueItsClosedForm) {
  ExpectAllRail(verification::RailFoundationChecks());
}

TEST(RailLineMap, ReproducesTheCantileverFieldAndRigidMotionsBetweenNodes) {
  ExpectAllRail(verification::RailMapChecks());
}

TEST(RailOnTrack, TwoLinesTiedByAFoundationFollowHetenyiWithTwiceK) {
  ExpectAllRail(verification::RailOnTrackChecks());
}

TEST(StaticCorrection, ReducedDeflectionErrorsMatchTheSpectrumAndTheCorrectionCloses) {
  ExpectAllRail(verification::StaticCorrectionChecks());
}

TEST(RailOnTrack, FreeLinesHaveSixRigidModesWithALongitudinalTie) {
  ExpectAllRail(verification::RailTrackRigidModeChecks());
}

// --- the modal map against the sparse map ---------------------------------------------
// two code paths (the sparse A times phi, the precomputed local rows of T phi) sum the
// same products in another order: <= ~40 ulp of the largest entry; limit 1e-13.
st::Model SkewLineOnPads() {
  st::Model m;
  m.materials.push_back({1, 2.06e11, std::nullopt, 0.3, 7850.0});
  m.sections.push_back({1, 7.75e-3, 3.09e-5, 5.12e-6, 2.0e-6, 0.0, 0.0});
  st::RailLine r{1, "rail", {}, 1, 1, Vector3d(0.1, 0.0, 1.0), std::nullopt};
  const Vector3d dir = Vector3d(1.0, 0.3, 0.05).normalized();
  for (int k = 0; k <= 20; ++k) {
    const Vector3d x = dir * (0.25 * k);
    m.AddNode(k, x[0], x[1], x[2]);
    r.nodes.push_back(k);
    m.springs.push_back({6 * k + 1, k, st::kUz, 5e7, 0.0});
    m.springs.push_back({6 * k + 2, k, st::kUy, 3e7, 0.0});
    m.springs.push_back({6 * k + 3, k, st::kRx, 1e5, 0.0});
    if (k % 5 == 0) m.springs.push_back({6 * k + 4, k, st::kUx, 2e7, 0.0});
  }
  // the last node a rigid-link slave of a node beside the line
  m.AddNode(100, 5.2 * dir[0], 5.2 * dir[1] + 0.4, 5.2 * dir[2]);
  m.FixAll(100);
  m.nodes[20].x_m = dir * 5.0;
  m.rigid_links.push_back({1, 100, 20});
  m.point_masses.push_back({1, 100, 100.0, Vector3d(1, 1, 1)});
  m.rail_lines.push_back(r);
  return m;
}

TEST(RailLineMap, ModalMapEqualsTheSparseMapTimesPhi) {
  st::Model m = SkewLineOnPads();
  m.supports.clear();  // node 100 free: the slave follows it
  const st::AssembledStructure s = st::Assemble(m);
  modal::ModalOptions o;
  o.n_modes = 15;
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
  const st::RailLineMap map(m, s, 1);
  const st::RailLineModalMap modal_map(map, modes.shapes);
  const Vector eta = Vector::LinSpaced(modes.size(), 1.0, -0.5);
  const Vector3d load(1.2e4, -7.0e4, 3.0e2);
  double worst = 0;
  for (double at : {0.0, 0.4, 1.33, 2.5, 3.99, 4.8, 5.0}) {
    const Matrix sparse = Matrix(map.Map(at, 0.02, 0.09)) * modes.shapes;
    const Matrix fast = modal_map.Map(at, 0.02, 0.09);
    const Vector f_sparse = modes.shapes.transpose() * map.GeneralizedForce(at, 0.02, 0.09, load);
    const Vector f_fast = modal_map.GeneralizedForce(at, 0.02, 0.09, load);
    const Vector3d d_sparse = map.SectionDisplacement(modes.shapes * eta, at, 0.02, 0.09);
    const Vector3d d_fast = modal_map.SectionDisplacement(eta, at, 0.02, 0.09);
    worst = std::max({worst, (sparse - fast).cwiseAbs().maxCoeff() / sparse.cwiseAbs().maxCoeff(),
                      (f_sparse - f_fast).cwiseAbs().maxCoeff() / f_sparse.cwiseAbs().maxCoeff(),
                      (d_sparse - d_fast).cwiseAbs().maxCoeff() / d_sparse.cwiseAbs().maxCoeff()});
    // the transpose use: the generalized force is (A phi)^T load
    EXPECT_LT((f_fast - fast.transpose() * load).cwiseAbs().maxCoeff(),
              1e-13 * f_fast.cwiseAbs().maxCoeff());
  }
  std::printf("modal map vs sparse map x phi: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

// --- refused inputs --------------------------------------------------------------------
void ExpectInputError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one containing \"" << part << "\"";
  } catch (const InputError& e) {
    std::printf("refused: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(RailLineMap, RefusesAStationOutsideTheLineAndWrongModeShapes) {
  const st::Model m = SkewLineOnPads();
  const st::AssembledStructure s = st::Assemble(m);
  const st::RailLineMap map(m, s, 1);
  std::printf("line length %.6f m, %zu elements\n", map.length_m(), map.elements().size());
  ExpectInputError([&] { map.Locate(-0.01); },
                   "rail line 1 (rail): s = -0.01 m is outside the line (0 to 5");
  ExpectInputError([&] { map.Map(5.5, 0, 0); }, "s = 5.5 m is outside the line");
  ExpectInputError([&] { st::RailLineMap(m, s, 7); }, "rail line 7 is not defined");
  ExpectInputError([&] { st::RailLineModalMap(map, Matrix::Zero(3, 2)); },
                   "mode shapes have 3 rows, the structure");
  // the ends are inside, and s at an inner node starts the next element
  const std::vector<double> stations = map.StationsM();
  EXPECT_EQ(map.Locate(map.length_m()).element, 19);
  EXPECT_EQ(map.Locate(map.length_m()).xi, 1.0);
  EXPECT_EQ(map.Locate(stations[1]).element, 1);
  EXPECT_EQ(map.Locate(stations[1]).xi, 0.0);
  EXPECT_EQ(map.Locate(map.length_m() * (1 + 1e-10)).element, 19);  // round-off slack
}

st::Model TwoLines(int track_nodes) {
  st::Model m;
  m.materials.push_back({1, 2.06e11, std::nullopt, 0.3, 7850.0});
  m.sections.push_back({1, 7.75e-3, 3.09e-5, 5.12e-6, 2.0e-6, 0.0, 0.0});
  st::RailLine rail{1, "rail", {}, 1, 1, Vector3d::UnitZ(), st::LineFoundation{}};
  rail.foundation->vertical_N_per_m2 = 4e7;
  rail.foundation->to_line = 2;
  st::RailLine track{2, "track", {}, 1, 1, Vector3d::UnitZ(), std::nullopt};
  for (int k = 0; k < 5; ++k) {
    m.AddNode(k, 0.5 * k, 0, 0.2);
    rail.nodes.push_back(k);
  }
  for (int k = 0; k < track_nodes; ++k) {
    m.AddNode(10 + k, 2.0 * k / (track_nodes - 1), 0, 0);
    track.nodes.push_back(10 + k);
  }
  m.rail_lines = {rail, track};
  return m;
}

TEST(LineFoundation, RefusesLinesThatDoNotLieSideBySide) {
  ExpectInputError([] { st::Assemble(TwoLines(4)); },
                   "rail line 1 (rail): foundation to rail line 2 (track): 5 nodes against 4");
  st::Model shifted = TwoLines(5);
  for (int k = 0; k < 5; ++k) shifted.nodes[5 + k].x_m[0] += 0.2;
  ExpectInputError([&] { st::Assemble(shifted); }, "node 0 is -0.2 m along the line from node 10");
  st::Model missing = TwoLines(5);
  missing.rail_lines[0].foundation->to_line = 9;
  ExpectInputError([&] { st::Assemble(missing); },
                   "rail line 1 (rail): foundation to_line 9 is not a rail line");
  st::Model self = TwoLines(5);
  self.rail_lines[0].foundation->to_line = 1;
  ExpectInputError([&] { st::Assemble(self); }, "foundation to_line is the line itself");
  st::Model negative = TwoLines(5);
  negative.rail_lines[0].foundation->roll_N_per_rad = -1.0;
  ExpectInputError([&] { st::Assemble(negative); },
                   "rail line 1 (rail): foundation roll_N_per_rad must be a number >= 0, got -1");
}

TEST(StaticCorrection, RefusesRigidModesAndAnUnsupportedStructure) {
  st::Model m = SkewLineOnPads();
  m.supports.clear();
  m.springs.clear();  // a free line: K singular
  const st::AssembledStructure s = st::Assemble(m);
  modal::ModalOptions o;
  o.n_modes = 8;
  o.shift_rad2_per_s2 = -1.0;
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
  ExpectInputError([&] { modal::StaticCorrection(s.stiffness, modes); },
                   "static correction: mode 1 has omega^2 = ");
  modal::Modes none;
  none.omega_squared.resize(0);
  none.shapes.resize(s.size(), 0);
  ExpectInputError(
      [&] { modal::StaticCorrection(s.stiffness, none, [&](int eq) { return s.DofLabel(eq); }); },
      "static correction: K ");
}

}  // namespace
}  // namespace rq
