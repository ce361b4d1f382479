// the 8-node solid (core/structure/solid_element.h) against independent answers: the
// checks of verification/solid_checks.h, plus what each part of the formulation does.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/structure/solid_element.h"
#include "core/verify.h"
#include "verification/solid_checks.h"

namespace rq {
namespace {

namespace st = structure;
using verification::Checks;

void ExpectAllSolid(const Checks& checks) {
  for (const verification::Check& c : checks) {
    std::printf("%-72s computed %.10g  expected %.10g  %s err %.3e (limit %.1e) %s\n",
                c.name.c_str(), c.computed, c.expected, c.absolute ? "abs" : "rel", c.Error(),
                c.limit, c.unit.c_str());
    EXPECT_TRUE(c.Passed()) << c.name << ": computed " << c.computed << ", expected " << c.expected
                            << " (" << c.reference << "), error " << c.Error() << " > " << c.limit;
  }
}

std::array<Eigen::Vector3d, 8> UnitCube() {
  return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0),
          Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1),
          Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 1, 1)};
}

// --- the verification checks -----------------------------------------------------------
TEST(SolidChecks, PatchTestOnTheDistortedSevenElementCube) {
  ExpectAllSolid(verification::SolidPatchChecks());
}
TEST(SolidChecks, CantileverAgainstBeamTheory) { ExpectAllSolid(verification::SolidCantileverChecks()); }
TEST(SolidChecks, SecondOrderConvergenceAndSaintVenantTorsion) {
  ExpectAllSolid(verification::SolidConvergenceChecks());
  // the figures behind the checks, and the clamped bar's, for the report.
  const double tim = verification::SolidCantileverTimoshenkoDeflection();
  double d[3];
  for (int k = 0; k < 3; ++k) {
    const int n = 1 << k;
    d[k] = verification::SolidCantileverTipDeflection(5 * n, n, n);
    std::printf("clamped bar %dx%dx%d: tip deflection %.8e m, / Timoshenko %.6f\n", 5 * n, n, n,
                d[k], d[k] / tim);
  }
  // the clamp's edges carry a stress singularity, so the static order is below 2.
  std::printf("clamped bar tip deflection: observed order %.3f (not asserted)\n",
              std::log2((d[1] - d[0]) / (d[2] - d[1])));
  const double j = verification::SaintVenantTorsionConstant(1.0, 1.0);
  for (int n : {2, 4, 8, 16})
    std::printf("twisted section %dx%d: J %.6f m^4, / Saint-Venant %.5f\n", n, n,
                verification::SolidSectionTorsionConstant(n),
                verification::SolidSectionTorsionConstant(n) / j);
  const double c_t = std::sqrt(2.1e11 / 2.0 * j / (7850.0 / 6.0));  // sqrt(G J / rho I_p)
  for (int k = 0; k < 3; ++k) {
    const int n = 1 << k;
    const auto f = verification::SolidBarModes(5 * n, n, n, false, 14);
    std::printf("free bar %dx%dx%d: bending %.4f, torsion %.4f rad/s (Saint-Venant %.4f)\n", 5 * n,
                n, n, f.bending.empty() ? NAN : f.bending[0],
                f.torsion.empty() ? NAN : f.torsion[0], std::numbers::pi / 10.0 * c_t);
  }
  const auto clamped = verification::SolidBarModes(20, 4, 4, true, 8);
  std::printf(
      "clamped bar 20x4x4: torsion %.4f rad/s vs Saint-Venant %.4f (clamp holds the "
      "warping)\n",
      clamped.torsion.empty() ? NAN : clamped.torsion[0], std::numbers::pi / 20.0 * c_t);
}
TEST(SolidChecks, RigidBodyModesAndMass) { ExpectAllSolid(verification::SolidRigidBodyChecks()); }
TEST(SolidChecks, BadElementsAreRefused) { ExpectAllSolid(verification::SolidInputChecks()); }

// --- the references themselves -----------------------------------------------------------
// with kGA -> infinity and no rotary inertia the Timoshenko equation is Euler-Bernoulli:
// 1 + cos x cosh x = 0, x = 1.87510407, 4.69409113 (e.g. Blevins (1979) Table 8-1).
TEST(SolidReferences, TimoshenkoCantileverReducesToEulerBernoulli) {
  const verification::TimoshenkoBeam eb{1.0, 1e12, 1.0, 0.0, 1.0};
  const std::vector<double> w = verification::TimoshenkoCantileverOmegas(eb, 2);
  std::printf("Timoshenko with kGA = 1e12 EI/L^2: %.8f %.8f vs 1.87510407^2, 4.69409113^2\n", w[0],
              w[1]);
  // the shear term changes omega by ~ EI / (kGA L^2) = 1e-12; bisection to 1e-15.
  EXPECT_NEAR(w[0] / std::pow(1.87510407, 2), 1.0, 1e-8);
  EXPECT_NEAR(w[1] / std::pow(4.69409113, 2), 1.0, 1e-8);
}

// Timoshenko & Goodier (1970) §109 table: k1 = 0.141 for b/h = 1, 0.229 for 2 (3 digits).
TEST(SolidReferences, SaintVenantTorsionConstantMatchesTheTable) {
  const double j1 = verification::SaintVenantTorsionConstant(1.0, 1.0);
  const double j2 = verification::SaintVenantTorsionConstant(2.0, 1.0) / 2.0;
  std::printf("Saint-Venant k1: %.6f (table 0.141), %.6f (table 0.229)\n", j1, j2);
  EXPECT_NEAR(j1, 0.141, 5e-4);
  EXPECT_NEAR(j2, 0.229, 5e-4);
}

// --- what each part of the formulation does ----------------------------------------------
// Taylor, Beresford & Wilson (1976): Wilson's modes with J(xi) fail the patch test once the
// element is not a parallelepiped; with J0 and det J0 / det J they pass.
TEST(SolidFormulation, TaylorCorrectionIsWhatPassesThePatchTest) {
  const double corrected = verification::SolidPatchDisplacementError({});
  const double uncorrected = verification::SolidPatchDisplacementError({true, false});
  const double trilinear = verification::SolidPatchDisplacementError({false, false});
  std::printf(
      "patch test interior error / max|u|: corrected %.3e, uncorrected %.3e, "
      "plain trilinear %.3e\n",
      corrected, uncorrected, trilinear);
  EXPECT_LT(corrected, 1e-10);
  EXPECT_LT(trilinear, 1e-10);  // conforming, so it passes too
  // a failure is an O(1) fraction of the distortion, not round-off.
  EXPECT_GT(uncorrected, 1e-6);
}

// the plain trilinear brick locks in bending (parasitic shear). in a brick of length a and
// depth b bent by u = c x z, its interpolation of w is linear, so gamma_xz = c x remains and
// the bending stiffness grows by 1 + (G / E) (a / b)^2 (energy of gamma_xz over that of
// eps_xx = c z: int G c^2 x^2 / int E c^2 z^2; the classic parasitic-shear estimate), 1.5 for the
// cubes of a 10x1x1 mesh at nu = 0: deflection x 2/3 (the 0.6 % shear part and the moment gradient
// aside: within 0.02). the incompatible modes make pure bending exact (below), leaving the
// moment-gradient error, O(h^2), within 2 % on this mesh.
TEST(SolidFormulation, IncompatibleModesRemoveShearLocking) {
  const double exact = verification::SolidCantileverTimoshenkoDeflection();
  const double with = verification::SolidCantileverTipDeflection(10, 1, 1);
  const double without = verification::SolidCantileverTipDeflection(10, 1, 1, {false, false});
  std::printf(
      "10x1x1 mesh tip deflection / Timoshenko: incompatible %.4f, trilinear %.4f "
      "(locking estimate 2/3)\n",
      with / exact, without / exact);
  EXPECT_NEAR(with / exact, 1.0, 0.02);
  EXPECT_NEAR(without / exact, 2.0 / 3.0, 0.02);
}

// --- element invariants ------------------------------------------------------------------
TEST(SolidElement, StiffnessSymmetricMassLumpsEvenlyOnABrick) {
  const st::SolidProperties p{2.1e11, 0.3, 7850.0};
  std::array<Eigen::Vector3d, 8> x = UnitCube();
  for (auto& xa : x) xa = Eigen::Vector3d(2.0 * xa[0], 1.0 * xa[1], 0.5 * xa[2]);
  const st::ElementMatrices24 c = st::SolidMatrices(3, x, p, st::MassKind::kConsistent);
  const st::ElementMatrices24 l = st::SolidMatrices(3, x, p, st::MassKind::kLumped);
  const double asym = (c.stiffness - c.stiffness.transpose()).norm() / c.stiffness.norm();
  std::printf(
      "brick: |K - K^T| / |K| %.2e, lumped diag %.6f kg (rho V / 8 = %.6f), "
      "consistent M_00 %.6f (rho V / 27 = %.6f)\n",
      asym, l.mass(0, 0), 7850.0 / 8.0, c.mass(0, 0), 7850.0 / 27.0);
  EXPECT_LT(asym, 1e-14);
  // HRZ of a brick: all 8 corners are alike, so each gets rho V / 8; the consistent
  // diagonal is rho V (2/3)^3 / 8 = rho V / 27 (1D: int N_a^2 = 2/3 of int N_a).
  for (int i = 0; i < 24; ++i) EXPECT_NEAR(l.mass(i, i), 7850.0 / 8.0, 1e-9);
  EXPECT_NEAR(c.mass(0, 0), 7850.0 / 27.0, 1e-9);
  EXPECT_NEAR((l.mass - Eigen::Matrix<double, 24, 24>(l.mass.diagonal().asDiagonal())).norm(), 0.0,
              0.0);
}

// a rectangular brick in pure bending (u = kappa x z, w = -kappa x^2 / 2, nu = 0):
// stresses sigma_xx = E kappa z are reproduced exactly by the incompatible modes.
TEST(SolidElement, PureBendingOfOneBrickIsExact) {
  const st::SolidProperties p{1e7, 0.0, 1.0};
  const std::array<Eigen::Vector3d, 8> x = UnitCube();
  const st::ElementMatrices24 e = st::SolidMatrices(1, x, p, st::MassKind::kConsistent);
  const double kappa = 1e-3;  // 1/m
  Eigen::Matrix<double, 24, 1> u;
  for (int a = 0; a < 8; ++a) {
    const double xa = x[a][0], za = x[a][2] - 0.5;
    u.segment<3>(3 * a) = Eigen::Vector3d(kappa * xa * za, 0.0, -kappa * xa * xa / 2.0);
  }
  // the nodal forces of pure bending are the couple of the end faces only: the linear
  // sigma_xx integrated against N_a, no shear and no transverse force.
  const Eigen::Matrix<double, 24, 1> f = e.stiffness * u;
  const std::array<st::Stress6, 8> s = st::SolidStresses(1, x, p, u);
  const std::array<Eigen::Vector3d, 8> g = st::SolidGaussPoints(x);
  double worst = 0.0, transverse = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double exact = p.E * kappa * (g[k][2] - 0.5);
    worst = std::max(worst, std::abs(s[k][0] - exact) / std::abs(exact));
    for (int c = 1; c < 6; ++c) worst = std::max(worst, std::abs(s[k][c]) / std::abs(exact));
  }
  for (int a = 0; a < 8; ++a) transverse = std::max(transverse, std::abs(f[3 * a + 2]));
  std::printf(
      "one brick, pure bending: worst stress error %.2e of sigma, max |f_z| %.2e N "
      "(f_x %.4f N)\n",
      worst, transverse, f[3]);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(transverse, 1e-10 * std::abs(f[3]));
}

TEST(SolidElement, InvertedElementNamesItself) {
  std::array<Eigen::Vector3d, 8> x = UnitCube();
  std::swap(x[1], x[3]);  // 0-1-2-3 now clockwise seen from 4-7
  std::swap(x[5], x[7]);
  try {
    st::SolidMatrices(17, x, {2.1e11, 0.3, 7850.0}, st::MassKind::kConsistent);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    std::printf("message: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("solid 17"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Jacobian determinant -0.125"), std::string::npos);
  }
}

}  // namespace
}  // namespace rq
