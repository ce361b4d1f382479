// the 4-node flat shell (core/structure/shell_element.h) against closed forms, published
// benchmarks and invariants; the verified figures are verification/shell_checks.h.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/structure/assembly.h"
#include "core/structure/model.h"
#include "core/structure/shell_element.h"
#include "core/verify.h"
#include "verification/shell_checks.h"

namespace rq {
namespace {

namespace st = structure;
using st::MassKind;
using st::ShellProperties;
using verification::Checks;

void ExpectAllShell(const Checks& checks) {
  for (const auto& c : checks) {
    std::printf("  %-78s %.10g vs %.10g %s (err %.2e, limit %.1e)\n", c.name.c_str(), c.computed,
                c.expected, c.unit.c_str(), c.Error(), c.limit);
    EXPECT_TRUE(c.Passed()) << c.name << ": computed " << c.computed << ", expected " << c.expected
                            << " (" << c.reference << "), error " << c.Error() << " > " << c.limit;
  }
}

const ShellProperties kSteel{2.1e11, 0.3, 7850.0, 0.02};

// a distorted, slightly tilted quad.
std::array<Eigen::Vector3d, 4> Quad() {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  return {r * Eigen::Vector3d(0, 0, 0), r * Eigen::Vector3d(1.1, 0.1, 0),
          r * Eigen::Vector3d(0.9, 0.8, 0), r * Eigen::Vector3d(-0.1, 0.7, 0)};
}

// --- one element ------------------------------------------------------------------------

// a rigid motion: translation a (3) and small rotation w (3) about point p (3), at nodes x.
st::Vector24 Rigid(const std::array<Eigen::Vector3d, 4>& x, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& w, const Eigen::Vector3d& p) {
  st::Vector24 u;
  for (int k = 0; k < 4; ++k) {
    u.segment<3>(6 * k) = a + w.cross(x[k] - p);
    u.segment<3>(6 * k + 3) = w;
  }
  return u;
}

TEST(ShellElement, OneDistortedElementHasExactlySixZeroEnergyModes) {
  for (bool incompatible : {true, false}) {
    const st::Matrix24 k =
        st::ShellMatrices(1, Quad(), kSteel, MassKind::kConsistent, {incompatible, 1.0}).stiffness;
    EXPECT_EQ((k - k.transpose()).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::SelfAdjointEigenSolver<st::Matrix24> es(k);
    const auto& ev = es.eigenvalues();
    // round-off of the zero eigenvalues: ~eps max|K| x 24; the 7th is a physical mode
    std::printf(
        "  one element (incompatible %d): |lambda_6| / lambda_24 = %.2e, "
        "lambda_7 / lambda_24 = %.2e\n",
        incompatible, std::abs(ev(5)) / ev(23), ev(6) / ev(23));
    EXPECT_LT(std::abs(ev(5)), 1e-12 * ev(23));
    EXPECT_GT(ev(6), 1e-9 * ev(23));
    // and the six are the rigid motions: K r = 0 for each
    const auto x = Quad();
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(d);
      const double scale = k.cwiseAbs().maxCoeff();
      EXPECT_LT((k * Rigid(x, e, Eigen::Vector3d::Zero(), x[0])).norm(), 1e-12 * scale);
      EXPECT_LT((k * Rigid(x, Eigen::Vector3d::Zero(), e, x[2])).norm(), 1e-12 * scale);
    }
  }
}

TEST(ShellElement, RenumberingTheNodesGivesTheSameMatrices) {
  // cyclic shift and reversal (which flips the normal): the same physical element
  const auto x = Quad();
  const auto ref = st::ShellMatrices(1, x, kSteel, MassKind::kConsistent);
  for (const std::array<int, 4>& order :
       {std::array<int, 4>{1, 2, 3, 0}, std::array<int, 4>{0, 3, 2, 1},
        std::array<int, 4>{2, 1, 0, 3}}) {
    std::array<Eigen::Vector3d, 4> y;
    for (int k = 0; k < 4; ++k) y[k] = x[order[k]];
    const auto got = st::ShellMatrices(1, y, kSteel, MassKind::kConsistent);
    double dk = 0, dm = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        dk = std::max(dk, (got.stiffness.block<6, 6>(6 * a, 6 * b) -
                           ref.stiffness.block<6, 6>(6 * order[a], 6 * order[b]))
                              .cwiseAbs()
                              .maxCoeff());
        dm = std::max(dm, (got.mass.block<6, 6>(6 * a, 6 * b) -
                           ref.mass.block<6, 6>(6 * order[a], 6 * order[b]))
                              .cwiseAbs()
                              .maxCoeff());
      }
    // round-off of sums of O(1e3) products of O(max|K|) terms
    std::printf("  renumbered %d%d%d%d: max |dK| / max|K| = %.2e, max |dM| / max|M| = %.2e\n",
                order[0], order[1], order[2], order[3], dk / ref.stiffness.cwiseAbs().maxCoeff(),
                dm / ref.mass.cwiseAbs().maxCoeff());
    EXPECT_LT(dk, 1e-11 * ref.stiffness.cwiseAbs().maxCoeff());
    EXPECT_LT(dm, 1e-12 * ref.mass.cwiseAbs().maxCoeff());
  }
}

TEST(ShellElement, MassOfRigidMotionsIsTheExactInertia) {
  // planar quad in (x, y) then tilted: area and polar moment by the polygon formulas
  const std::array<Eigen::Vector2d, 4> q = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1.1, 0.1),
                                            Eigen::Vector2d(0.9, 0.8), Eigen::Vector2d(-0.1, 0.7)};
  double area = 0, ixx = 0, iyy = 0;  // about node 0
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = q[i], b = q[(i + 1) % 4];
    const double c = a.x() * b.y() - b.x() * a.y();
    area += c / 2;
    ixx += c * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) / 12;
    iyy += c * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) / 12;
  }
  const auto x = Quad();
  const Eigen::Vector3d n = (x[2] - x[0]).cross(x[3] - x[1]).normalized();
  const double rho_t = kSteel.rho * kSteel.thickness_m;
  const double rot = kSteel.rho * std::pow(kSteel.thickness_m, 3) / 12;
  for (MassKind kind : {MassKind::kConsistent, MassKind::kLumped}) {
    const st::Matrix24 m = st::ShellMatrices(1, x, kSteel, kind).mass;
    EXPECT_GT(m.diagonal().minCoeff(), 0.0);
    for (int d = 0; d < 3; ++d) {
      const st::Vector24 r = Rigid(x, Eigen::Vector3d::Unit(d), Eigen::Vector3d::Zero(), x[0]);
      EXPECT_NEAR(r.dot(m * r), rho_t * area, 1e-12 * rho_t * area);
    }
    if (kind == MassKind::kLumped) {
      EXPECT_EQ((m - st::Matrix24(m.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
      continue;
    }
    // rotation about the normal through node 0: the bilinear field is exact for a linear
    // one, so r^T M r = rho t I_polar + (rho t^3 / 12) A (drilling inertia)
    const st::Vector24 r = Rigid(x, Eigen::Vector3d::Zero(), n, x[0]);
    const double want = rho_t * (ixx + iyy) + rot * area;
    std::printf("  consistent mass, spin about the normal: %.12g vs %.12g kg m^2\n", r.dot(m * r),
                want);
    EXPECT_NEAR(r.dot(m * r), want, 1e-12 * want);
  }
}

// --- bad elements ---------------------------------------------------------------------

void ExpectInputError(const std::array<Eigen::Vector3d, 4>& x, const ShellProperties& p,
                      const std::string& words) {
  try {
    st::ShellMatrices(42, x, p, MassKind::kConsistent);
    ADD_FAILURE() << "no InputError for " << words;
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::printf("  InputError: %s\n", what.c_str());
    EXPECT_NE(what.find("shell 42"), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(ShellErrors, BadElementsAreNamed) {
  using V = Eigen::Vector3d;
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)}, kSteel, "degenerate");
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(1, 1, 0)}, kSteel,
                   "degenerate");  // crossed
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(1, 1, 0.1), V(0, 1, 0)}, kSteel, "warped");
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(0.3, 0.3, 0), V(0, 1, 0)}, kSteel, "badly shaped");
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(0.2, 1, 0), V(1, 1.2, 0)}, kSteel, "badly shaped");
  ExpectInputError({V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(1, 1, 0)}, kSteel, "badly shaped");
  ShellProperties p = kSteel;
  p.nu = 0.5;
  ExpectInputError(Quad(), p, "Poisson ratio 0.5");
  p = kSteel;
  p.thickness_m = 0;
  ExpectInputError(Quad(), p, "thickness 0");
}

TEST(ShellErrors, AssemblyNamesTheShell) {
  st::Model m;
  st::Material mat;
  mat.id = 1;
  mat.youngs_modulus_Pa = 2.1e11;
  mat.poisson_ratio = 0.3;
  mat.density_kg_per_m3 = 7850;
  m.materials.push_back(mat);
  m.AddNode(1, 0, 0, 0);
  m.AddNode(2, 1, 0, 0);
  m.AddNode(3, 1, 1, 0.2);
  m.AddNode(4, 0, 1, 0);
  m.shells.push_back({7, {1, 2, 3, 4}, 1, 0.01});
  try {
    st::Assemble(m);
    ADD_FAILURE() << "warped shell accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shell 7 is warped"), std::string::npos) << e.what();
  }
}

// --- verified figures ---------------------------------------------------------------------

TEST(ShellPatch, MacNealHarderMembraneAndBendingPatchesAreExact) {
  ExpectAllShell(verification::ShellPatchChecks());
}

TEST(ShellRigidBody, FreeShellsHaveSixZeroModesAndRotationInvariantFrequencies) {
  ExpectAllShell(verification::ShellRigidBodyChecks());
}

TEST(ShellCantilever, StraightBeamMatchesBeamTheory) {
  ExpectAllShell(verification::ShellCantileverChecks());
}

// compliance f^T K^-1 f (here P x mean tip v) can only grow when the trial space grows
// (incompatible modes: K_c = K_cc - K_ca K_aa^-1 K_ac <= K_cc) and only shrink when a
// positive semi-definite term grows (the drilling penalty gamma); printed: how stiff plain
// Q4 is in in-plane bending, and the distorted MacNeal-Harder meshes (a 4-node membrane
// that passes the patch test locks on trapezoids: MacNeal 1987).
TEST(ShellCantilever, InPlaneBendingComplianceOrdersAsEnergyRequires) {
  using verification::BeamMesh;
  const double beam = 0.1080936;  // m, MacNeal & Harder (1985)
  for (BeamMesh shape : {BeamMesh::kRectangles, BeamMesh::kParallelograms, BeamMesh::kTrapezoids}) {
    const double qm6_soft =
        verification::ShellBeamTip(6, st::kUy, 1, 0, false, {true, 1e-6}, shape);
    const double qm6 = verification::ShellBeamTip(6, st::kUy, 1, 0, false, {true, 1.0}, shape);
    const double q4_soft =
        verification::ShellBeamTip(6, st::kUy, 1, 0, false, {false, 1e-6}, shape);
    const double q4 = verification::ShellBeamTip(6, st::kUy, 1, 0, false, {false, 1.0}, shape);
    const double transverse = verification::ShellBeamTip(6, st::kUz, 1, 0, false, {}, shape);
    std::printf(
        "  straight beam 6x1 %-14s in-plane tip v / 0.1081: Q4+IM %.4f (gamma->0 %.4f), "
        "plain Q4 %.4f (gamma->0 %.4f); transverse w / 0.4321: %.4f\n",
        shape == BeamMesh::kRectangles       ? "rectangles"
        : shape == BeamMesh::kParallelograms ? "parallelograms"
                                             : "trapezoids",
        qm6 / beam, qm6_soft / beam, q4 / beam, q4_soft / beam, transverse / 0.4320936);
    EXPECT_GE(qm6_soft, qm6 * (1 - 1e-12));
    EXPECT_GE(q4_soft, q4 * (1 - 1e-12));
    EXPECT_GE(qm6, q4 * (1 - 1e-12));
    EXPECT_GE(qm6_soft, q4_soft * (1 - 1e-12));
  }
  for (int n : {12, 24, 48})
    std::printf(
        "  straight beam %dx1 rectangles: Q4+IM %.5f (1 - 1/(4N^2) = %.5f), plain Q4 %.4f\n", n,
        verification::ShellBeamTip(n, st::kUy, 1, 0, false, {}) / beam, 1 - 0.25 / (n * n),
        verification::ShellBeamTip(n, st::kUy, 1, 0, false, {false, 1.0}) / beam);
}

TEST(ShellPlate, SimplySupportedPlateFrequenciesMatchKirchhoffWithoutLocking) {
  ExpectAllShell(verification::ShellPlateFrequencyChecks());
}

TEST(ShellPlate, FundamentalFrequencyConvergesAtSecondOrderForBothMasses) {
  ExpectAllShell(verification::ShellConvergenceChecks());
}

}  // namespace
}  // namespace rq
