// finite elements (core/structure) and modal analysis (core/modal) against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/modal/modal_analysis.h"
#include "core/modal/modal_reduction.h"
#include "core/structure/assembly.h"
#include "core/structure/model.h"
#include "core/structure/sections.h"
#include "core/verify.h"
#include "verification/beam_checks.h"

namespace rq {
namespace {

using structure::AssembledStructure;
using structure::Model;
using structure::Section;
namespace st = structure;

constexpr double kSteelE = 2.1e11;     // Pa, steel
constexpr double kRho = 7850.0;   // kg/m^3
constexpr double kSteelNu = 0.3;

void AddSteelMaterial(Model& m, int id = 1, double density = kRho, double e = kSteelE) {
  st::Material mat;
  mat.id = id;
  mat.youngs_modulus_Pa = e;
  mat.poisson_ratio = kSteelNu;
  mat.density_kg_per_m3 = density;
  m.materials.push_back(mat);
}

modal::Modes Solve(const AssembledStructure& s, int n_modes, double shift = 0.0) {
  modal::ModalOptions o;
  o.n_modes = n_modes;
  o.shift_rad2_per_s2 = shift;
  o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
  return modal::SolveModes(s.stiffness, s.mass, o);
}

// a straight beam along global x in n_el elements, bending in the x-y plane only (ux,
// uz, rx, ry held at every node; the local y axis is global y, so Iz and Ay act).
Model PlanarBeam(int n_el, double length, const Section& sec) {
  Model m;
  AddSteelMaterial(m);
  m.sections.push_back(sec);
  for (int i = 0; i <= n_el; ++i) {
    m.AddNode(i, length * i / n_el, 0.0, 0.0);
    m.Fix(i, {st::kUx, st::kUz, st::kRx, st::kRy});
  }
  for (int e = 0; e < n_el; ++e)
    m.beams.push_back({e, e, e + 1, 1, sec.id, Eigen::Vector3d(0, 1, 0)});
  return m;
}

double RelErr(double got, double want) { return std::abs(got / want - 1.0); }

// --- closed forms: the checks of verification/beam_checks.cpp -----------------------
// cantilever and simply supported beams (3 modes, 0.5 %), a deep Timoshenko beam, a
// fixed-free bar against its discrete dispersion relation, a free-free 3D beam (6 rigid
// modes, first elastic) and a portal frame's sway; each tolerance is derived there.
TEST(BeamChecks, EveryFigureMeetsItsClosedForm) {
  for (const verification::Check& c : verification::BeamChecks()) {
    std::printf("%-6s %-66s %.9g vs %.9g, err %.2e (limit %.1e)\n", c.group.c_str(),
                c.name.c_str(), c.computed, c.expected, c.Error(), c.limit);
    EXPECT_TRUE(c.Passed()) << c.name << ": " << c.computed << " vs " << c.expected
                            << " (" << c.reference << "), error " << c.Error();
  }
}

constexpr int kBeamElements = 20;
constexpr double kBeamLength = 10.0;

Section SlenderSection() { return st::RectangleSection(1, 0.3, 0.5); }

// a free beam in an arbitrary direction
Model FreeBeam3d() {
  Model m;
  AddSteelMaterial(m);
  m.sections.push_back(SlenderSection());
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, 3).normalized();
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector3d x = dir * kBeamLength * i / 10.0;
    m.AddNode(i, x[0], x[1], x[2]);
  }
  for (int e = 0; e < 10; ++e) m.beams.push_back({e, e, e + 1, 1, 1, Eigen::Vector3d(0, 0, 1)});
  return m;
}


TEST(ModalErrors, AFreeStructureWithoutShiftIsReportedBeforeTheEigenSolve) {
  const AssembledStructure s = st::Assemble(FreeBeam3d());
  try {
    Solve(s, 8);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid-body mode"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("node "), std::string::npos) << e.what();
  }
}

// the rotations of a node only trusses reach carry nothing and are dropped; a
// translation a truss does not hold is a mechanism, named before the eigen-solve.
TEST(ModalErrors, TrussNodeRotationsAreDroppedAndAMechanismIsNamed) {
  Model m;
  AddSteelMaterial(m);
  m.sections.push_back(st::CircleSection(1, 0.05));
  m.AddNode(1, 0, 0, 0);
  m.AddNode(2, 1, 0, 0);
  m.FixAll(1);
  m.Fix(2, {st::kUy, st::kUz});
  m.trusses.push_back({4, 1, 2, 1, 1});
  const AssembledStructure s = st::Assemble(m);
  ASSERT_EQ(s.size(), 1);  // ux of node 2 only
  // one consistent-mass bar element, fixed-free: K = EA/L, M = rho A L / 3
  const st::Material& steel = m.materials.front();
  const double want = 3.0 * steel.youngs_modulus_Pa / steel.density_kg_per_m3;
  EXPECT_LT(RelErr(Solve(s, 1).omega_squared[0], want), 1e-12);

  m.supports.back().fixed[st::kUy] = false;
  try {
    Solve(st::Assemble(m), 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("node 2 uy"), std::string::npos) << e.what();
  }
}

// --- participation and normalisation ---------------------------------------------------
// an L-shaped 3D cantilever frame with a point mass, lumped: the free translational mass
// is closed form (each element puts m_e / 2 on each end node, the fixed base's share is
// lost), and with every mode kept sum_i Gamma_id^2 = r^T M r exactly (completeness of
// the M-orthonormal modes); 1e-8 allows the dense solver's round-off.
Model LFrame(st::MassKind kind) {
  Model m;
  m.mass_kind = kind;
  AddSteelMaterial(m);
  m.sections.push_back(st::RectangleSection(1, 0.2, 0.3));
  m.AddNode(0, 0, 0, 0);
  m.AddNode(1, 0, 0, 3);
  m.AddNode(2, 2, 0, 3);
  m.AddNode(3, 2, 1.5, 3);
  m.FixAll(0);
  m.beams.push_back({1, 0, 1, 1, 1, Eigen::Vector3d(1, 0, 0)});
  m.beams.push_back({2, 1, 2, 1, 1, Eigen::Vector3d(0, 0, 1)});
  m.beams.push_back({3, 2, 3, 1, 1, Eigen::Vector3d(0, 0, 1)});
  m.point_masses.push_back({1, 3, 500.0, Eigen::Vector3d(10, 20, 30)});
  return m;
}

TEST(Participation, EffectiveMassesOfAllModesSumToTheTotalMass) {
  const AssembledStructure s = st::Assemble(LFrame(st::MassKind::kLumped));
  ASSERT_EQ(s.size(), 18);
  const modal::Modes modes = Solve(s, s.size());
  const modal::Participation p =
      modal::ComputeParticipation(modes, s.mass, s.TranslationInfluence());
  const double a = 0.2 * 0.3, me1 = kRho * a * 3, me2 = kRho * a * 2, me3 = kRho * a * 1.5;
  const double free_mass = me1 / 2 + me2 + me3 + 500.0;
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(p.total_mass_kg[d], free_mass, 1e-12 * free_mass) << d;
    EXPECT_NEAR(p.effective_mass_kg.col(d).sum(), free_mass, 1e-8 * free_mass) << d;
    EXPECT_NEAR(p.fraction[d], 1.0, 1e-8) << d;
  }
  // the same completeness with consistent mass (total = r^T M r, no closed form needed)
  const AssembledStructure c = st::Assemble(LFrame(st::MassKind::kConsistent));
  const modal::Participation pc =
      modal::ComputeParticipation(Solve(c, c.size()), c.mass, c.TranslationInfluence());
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(pc.fraction[d], 1.0, 1e-8) << d;
}

// phi^T M phi = I and phi^T K phi = diag(omega^2) to round-off: the Lanczos vectors are
// M-orthogonal to ~tolerance and then re-orthonormalised; 1e-9 leaves room for both.
TEST(Participation, ModesAreMassNormalisedAndStiffnessOrthogonal) {
  Model m = FreeBeam3d();
  m.FixAll(0);
  const AssembledStructure s = st::Assemble(m);
  const modal::Modes modes = Solve(s, 12);
  const Matrix mm = modes.shapes.transpose() * (s.mass * modes.shapes);
  const Matrix kk = modes.shapes.transpose() * (s.stiffness * modes.shapes);
  const Matrix want_k = modes.omega_squared.asDiagonal();
  EXPECT_LT((mm - Matrix::Identity(12, 12)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((kk - want_k).cwiseAbs().maxCoeff(), 1e-9 * modes.omega_squared.maxCoeff());
  for (int i = 1; i < 12; ++i) EXPECT_LE(modes.omega_squared[i - 1], modes.omega_squared[i]);
}

// --- reduction -------------------------------------------------------------------------
// Rayleigh coefficients from (omega_1, omega_2, zeta) give exactly zeta at both
// frequencies: c_ii / (2 omega_i) = (a / omega_i + b omega_i) / 2 = zeta.
TEST(ModalReduction, RayleighDampingHasTheRequestedRatioAtBothFrequencies) {
  Model m = PlanarBeam(kBeamElements, kBeamLength, SlenderSection());
  m.Fix(0, {st::kUy, st::kRz});
  const AssembledStructure s = st::Assemble(m);
  const modal::Modes modes = Solve(s, 4);
  const Vector w = modes.omega();
  const auto r = modal::RayleighFromTwoFrequencies(w[0], w[2], 0.02);
  const SecondOrderSystem sys = modal::ReduceWithRayleigh(modes, r);
  ASSERT_TRUE(sys.is_modal());
  ASSERT_EQ(sys.size(), 4);
  EXPECT_NEAR(sys.damping().coeff(0, 0) / (2 * w[0]), 0.02, 1e-12);
  EXPECT_NEAR(sys.damping().coeff(2, 2) / (2 * w[2]), 0.02, 1e-12);
  EXPECT_NEAR(sys.omega_squared()[1], modes.omega_squared[1], 0.0);

  // modal ratios plus a tip dashpot c: C~ = diag(2 zeta omega) + c phi_tip phi_tip^T
  m.springs.push_back({1, kBeamElements, st::kUy, 0.0, 1e3});
  const AssembledStructure sd = st::Assemble(m);
  const modal::Modes md = Solve(sd, 4);
  const SecondOrderSystem sysd =
      modal::ReduceWithModalDamping(md, Vector::Constant(4, 0.05), sd.damping);
  const int tip = sd.Equation(kBeamElements, st::kUy);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double want = (i == j ? 2 * 0.05 * md.omega()[i] : 0.0) +
                          1e3 * md.shapes(tip, i) * md.shapes(tip, j);
      EXPECT_NEAR(sysd.damping().coeff(i, j), want, 1e-9 * std::abs(want) + 1e-12);
    }
}

// --- section helpers -----------------------------------------------------------------
// the I section against a rolled section's tabulated values: UK universal beam
// 254 x 146 x 31 (BS 4-1 tables: h 251.4, b 146.1, tw 6.0, tf 8.6, root radius 7.6 mm;
// A 39.7 cm^2, Iy 4413 cm^4, Iz 448 cm^4). the helper has no fillets: their area is
// 4 (1 - pi/4) r^2 = 0.50 cm^2 (1.3 % of A) and they sit near the web, adding ~1.5 % to
// Iy and little to Iz; so 2 %, 2 % and 0.5 %.
TEST(Sections, ISectionMatchesARolledBeamTableBarTheFillets) {
  const Section s = st::ISection(1, 0.2514, 0.1461, 0.0086, 0.0060);
  std::printf("UB 254x146x31: A %.2f cm^2 (39.7), Iy %.0f cm^4 (4413), Iz %.1f cm^4 (448)\n",
              s.area_m2 * 1e4, s.iy_m4 * 1e8, s.iz_m4 * 1e8);
  EXPECT_LT(RelErr(s.area_m2, 39.7e-4), 0.02);
  EXPECT_LT(RelErr(s.iy_m4, 4413e-8), 0.02);
  EXPECT_LT(RelErr(s.iz_m4, 448e-8), 0.005);
  EXPECT_THROW(st::ISection(2, 0.01, 0.1, 0.006, 0.006), InputError);
}

// --- bad meshes ------------------------------------------------------------------------
void ExpectInputError(const Model& m, const std::string& part1, const std::string& part2) {
  try {
    st::Assemble(m);
    FAIL() << "expected InputError with '" << part1 << "'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(part1), std::string::npos) << what;
    EXPECT_NE(what.find(part2), std::string::npos) << what;
  }
}

Model TwoNodes() {
  Model m;
  AddSteelMaterial(m);
  m.sections.push_back(SlenderSection());
  m.AddNode(1, 0, 0, 0);
  m.AddNode(2, 1, 0, 0);
  return m;
}

TEST(MeshErrors, EachBadElementIsNamed) {
  Model m = TwoNodes();
  m.beams.push_back({7, 1, 99, 1, 1, Eigen::Vector3d(0, 1, 0)});
  ExpectInputError(m, "beam 7", "node 99 is not defined");

  m = TwoNodes();
  m.AddNode(3, 1, 0, 0);
  m.beams.push_back({8, 2, 3, 1, 1, Eigen::Vector3d(0, 1, 0)});
  ExpectInputError(m, "beam 8", "zero length");

  m = TwoNodes();
  m.AddNode(3, 1, 0, 0);
  m.trusses.push_back({18, 2, 3, 1, 1});
  ExpectInputError(m, "truss 18", "zero length");

  m = TwoNodes();
  m.beams.push_back({9, 1, 2, 1, 5, Eigen::Vector3d(0, 1, 0)});
  ExpectInputError(m, "beam 9", "section 5 is not defined");

  m = TwoNodes();
  m.trusses.push_back({19, 1, 2, 3, 1});
  ExpectInputError(m, "truss 19", "material 3 is not defined");

  m = TwoNodes();
  m.beams.push_back({10, 1, 2, 1, 1, Eigen::Vector3d(-2, 0, 0)});
  ExpectInputError(m, "beam 10", "parallel to the beam axis");

  m = TwoNodes();
  m.point_masses.push_back({11, 42, 1.0, Eigen::Vector3d::Zero()});
  ExpectInputError(m, "point mass 11", "node 42 is not defined");
}

}  // namespace
}  // namespace rq
