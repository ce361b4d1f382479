// Hertz elliptical contact (core/contact/hertz.h) against closed forms, an independent
// quadrature of the Hertz potential integrals, and its own inverse.
#include "core/contact/hertz.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/types.h"
#include "core/verify.h"
#include "verification/contact_checks.h"

namespace rq::contact {
namespace {

constexpr double kHertzEps = std::numeric_limits<double>::epsilon();

// steel on steel, E = 2.1e11 Pa, nu = 0.3: E* = E / (2 (1 - nu^2)).
constexpr double kEStar = 2.1e11 / (2.0 * (1.0 - 0.09));

// independent answer, verification::HertzIntegrals (contact_checks.h, shared with
// `railquake verify train`): the surface displacement under the ellipsoidal pressure
// p0 sqrt(1 - x^2/a^2 - y^2/b^2) is the classical potential (Love 1929; Johnson 1985 §3.7)
//   u_z = (p0 a b / (2 E*)) int_0^inf [1 - x^2/(a^2+w) - y^2/(b^2+w)] dw / Delta(w),
//   Delta = sqrt((a^2+w)(b^2+w) w),
// so delta = c I0, A = c IA, B = c IB with c = p0 a b / (2 E*). with w = (s tan t)^2,
// s = sqrt(ab), each integral is over t in [0, pi/2] of a smooth, even, pi-periodic
// function, where the trapezoid rule converges geometrically; 4000 panels are far
// past convergence (checked: 2000 panels agree to 1e-15). no elliptic integral used.

TEST(Hertz, CombinedModulusSteel) {
  EXPECT_NEAR(CombinedModulus({}, {}) / kEStar, 1.0, 4 * kHertzEps);
}

// circle: A = B = 1 / (2R): a = (3 N R / (4 E*))^{1/3}, delta = a^2 / R,
// p0 = 3 N / (2 pi a^2), K_H = (4/3) E* sqrt(R) (Hertz 1882; Johnson §4.2).
TEST(Hertz, SphereClosedForm) {
  const double R = 0.05, N = 1.0e4;
  const HertzContact h(0.5 / R, 0.5 / R);
  const HertzState s = h.AtForce(N);
  const double a = std::cbrt(3.0 * N * R / (4.0 * kEStar));
  // a few roundings of cbrt/sqrt each: 16 eps
  EXPECT_NEAR(s.a_m / a, 1.0, 16 * kHertzEps);
  EXPECT_NEAR(s.b_m / a, 1.0, 16 * kHertzEps);
  EXPECT_NEAR(s.approach_m / (a * a / R), 1.0, 16 * kHertzEps);
  EXPECT_NEAR(s.max_pressure_Pa / (3.0 * N / (2.0 * kPi * a * a)), 1.0, 16 * kHertzEps);
  EXPECT_NEAR(h.K_H() / (4.0 / 3.0 * kEStar * std::sqrt(R)), 1.0, 16 * kHertzEps);
}

// the ellipse shape against 40-digit values of eq. (4.39) solved with mpmath 1.3
// (ellipk, ellipe, findroot at mp.dps = 40), printed to 20 digits.
TEST(Hertz, EllipseShapeAgainstHighPrecision) {
  struct Row {
    double ratio, k_prime;
  };
  const Row rows[] = {{1.00000001, 0.99999999333333338889}, {1.000001, 0.9999993333338888884},
                      {1.0001, 0.99993333888839819274},     {1.01, 0.99338840256716475074},
                      {1.5333, 0.75223312537514366188},     {2.0, 0.6305957014280997047},
                      {10.0, 0.22224951924622137648},       {100.0, 0.054984018057118763645},
                      {1e4, 0.0041248573583856217413},      {1e6, 0.00034595003844773865963},
                      {1e8, 0.000030449128970768588465},    {1e10, 2.7535665805154895995e-6}};
  for (const Row& r : rows) {
    const EllipseShape s = SolveEllipseShape(r.ratio);
    // near the circle k' is fixed by ratio - 1, which itself carries the rounding of
    // ratio (eps / (ratio - 1) relative in e^2); elsewhere the solve is to ~4 eps.
    EXPECT_NEAR(s.k_prime / r.k_prime, 1.0, 8 * kHertzEps) << "ratio " << r.ratio;
    EXPECT_LE(s.iterations, 8) << "ratio " << r.ratio;
  }
}

// K(e), E(e) from the AGM at the solved shape against mpmath 1.3 (ellipk, ellipe at
// mp.dps = 40, at the 40-digit root of eq. 4.39). (libstdc++'s std::comp_ellint_2 was
// measured 1.1e-13 off at ratio 10, so it is not the reference.) tolerance 16 eps:
// the AGM's few roundings plus the solve's k' error times dlnK/dlnk' = O(1).
TEST(Hertz, EllipticIntegralsAgainstHighPrecision) {
  struct Row {
    double ratio, K, E;
  };
  const Row rows[] = {{1.01, 1.5760106207594194697, 1.5656078960863902658},
                      {1.5, 1.789765095042285751, 1.3911375419208458282},
                      {3.0, 2.1882721327064402443, 1.2001805533524876657},
                      {10.0, 2.9142026886672580778, 1.0598843439393569419},
                      {100.0, 4.2894954514065628554, 1.0057300201937898167},
                      {1e6, 9.3555108020025360731, 1.0000005299201013622}};
  for (const Row& r : rows) {
    const EllipseShape s = SolveEllipseShape(r.ratio);
    EXPECT_NEAR(s.K / r.K, 1.0, 16 * kHertzEps) << r.ratio;
    EXPECT_NEAR(s.E / r.E, 1.0, 16 * kHertzEps) << r.ratio;
  }
}

// wheel r = 0.46 m, coned tread, on a rail head crown R = 0.3 m (the brief's case),
// 70 and 100 kN: the computed a, b, p0 fed to the quadrature must give back the input
// A, B and the computed approach.
TEST(Hertz, WheelOnRailAgainstQuadrature) {
  const Curvatures c = WheelOnStraightRail(0.46, 0.0, 1.0 / 0.3);
  EXPECT_FALSE(c.B_floored);
  EXPECT_DOUBLE_EQ(c.A_1_per_m, 0.5 / 0.46);
  EXPECT_DOUBLE_EQ(c.B_1_per_m, 0.5 / 0.3);
  const HertzContact h(c);
  for (double n_kN : {70.0, 100.0}) {
    const HertzState s = h.AtForce(n_kN * 1e3);
    const verification::HertzQuadrature q =
        verification::HertzIntegrals(s.a_m, s.b_m, s.max_pressure_Pa, kEStar);
    std::printf("  wheel 0.46 m / rail crown 0.3 m, N = %.0f kN: a = %.4f mm, b = %.4f mm, "
                "delta = %.5f mm, p0 = %.1f MPa; quadrature A/A = %.15f, B/B = %.15f, "
                "delta/delta = %.15f\n",
                n_kN, s.a_m * 1e3, s.b_m * 1e3, s.approach_m * 1e3, s.max_pressure_Pa * 1e-6,
                q.A / c.A_1_per_m, q.B / c.B_1_per_m, q.delta / s.approach_m);
    // trapezoid converged, so only rounding (~n eps with n = 4000 terms) remains: 1e-12
    EXPECT_NEAR(q.A / c.A_1_per_m, 1.0, 1e-12);
    EXPECT_NEAR(q.B / c.B_1_per_m, 1.0, 1e-12);
    EXPECT_NEAR(q.delta / s.approach_m, 1.0, 1e-12);
    EXPECT_GT(s.a_m, s.b_m);  // longer along the smaller curvature A (rolling)
  }
}

// the other orientation (A > B, lateral ellipse) by swapping: a and b swap exactly.
TEST(Hertz, OrientationSwap) {
  const HertzState s1 = HertzContact(1.0, 4.0).AtForce(5e4);
  const HertzState s2 = HertzContact(4.0, 1.0).AtForce(5e4);
  EXPECT_DOUBLE_EQ(s1.a_m, s2.b_m);
  EXPECT_DOUBLE_EQ(s1.b_m, s2.a_m);
  EXPECT_DOUBLE_EQ(s1.approach_m, s2.approach_m);
}

// line-contact trend: as B / A -> inf the central strip behaves as a cylinder of
// curvature 2B under the line load q = (pi/2) p0 b, whose half-width is
// b_line = sqrt(4 q / (2 B pi E*)) (Johnson §4.3), i.e. b_line / b = p0 / (B E* b),
// and by the exact solution p0 / (B E* b) = (A + B) / (B E(e)) -> 1. the error must fall
// with every decade of the ratio.
TEST(Hertz, LineContactTrend) {
  double previous = 1.0;
  for (double ratio : {10.0, 100.0, 1e3, 1e4, 1e6}) {
    const HertzContact h(1.0, ratio);
    const HertzState s = h.AtForce(1e4);
    const double q = 0.5 * kPi * s.max_pressure_Pa * s.b_m;
    const double b_line = std::sqrt(4.0 * q / (2.0 * ratio * kPi * kEStar));
    const double err = std::abs(b_line / s.b_m - 1.0);
    std::printf("  B/A = %g: b_line / b - 1 = %.3e\n", ratio, err);
    EXPECT_LT(err, previous);
    previous = err;
  }
  EXPECT_LT(previous, 1e-4);
}

// the inverse and the stiffness: N(delta(N)) = N, dN/ddelta against a central
// difference (step 1e-4 delta: truncation (h^2/6) N''' / N' ~ 1e-9, rounding ~1e-12).
TEST(Hertz, InverseAndStiffness) {
  const HertzContact h(WheelOnStraightRail(0.43, -1.0 / 0.5, 1.0 / 0.3));
  for (double n : {1.0, 1e3, 7e4, 1e5, 1e6}) {
    const HertzState s = h.AtForce(n);
    EXPECT_NEAR(h.NormalForce(s.approach_m) / n, 1.0, 8 * kHertzEps) << n;
    const HertzState back = h.AtApproach(s.approach_m);
    EXPECT_NEAR(back.a_m / s.a_m, 1.0, 8 * kHertzEps);
    const double d = s.approach_m, dd = 1e-4 * d;
    const double fd = (h.NormalForce(d + dd) - h.NormalForce(d - dd)) / (2.0 * dd);
    EXPECT_NEAR(h.Stiffness(d) / fd, 1.0, 1e-8) << n;
  }
  EXPECT_EQ(h.NormalForce(-1e-6), 0.0);
  EXPECT_EQ(h.Stiffness(0.0), 0.0);
}

// the table fast path against the exact solve at 20 000 ratios between the nodes.
TEST(Hertz, FastPathAccuracy) {
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double ratio = std::exp(std::log(1e10) * (i + 0.37) / 20000.0);
    const EllipseShape a = SolveEllipseShape(ratio), b = EllipseShapeFast(ratio);
    worst = std::max({worst, std::abs(b.k_prime / a.k_prime - 1.0), std::abs(b.K / a.K - 1.0),
                      std::abs(b.E / a.E - 1.0)});
  }
  std::printf("  fast path: largest relative error of k', K, E = %.2e\n", worst);
  EXPECT_LT(worst, 1e-10);  // the documented bound
  const HertzContact exact(1.087, 1.667), fast(1.087, 1.667, {}, {}, ShapeSolve::kTable);
  EXPECT_NEAR(fast.K_H() / exact.K_H(), 1.0, 3e-10);
}

TEST(Hertz, ConformalFloorAndRefusals) {
  // wheel hollow of radius 0.25 m on a 0.3 m crown: B = (-4 + 3.33)/2 < 0 -> floored
  const Curvatures c = WheelOnStraightRail(0.46, -1.0 / 0.25, 1.0 / 0.3, 0.01);
  EXPECT_TRUE(c.B_floored);
  EXPECT_LT(c.B_unfloored_1_per_m, 0.0);
  EXPECT_DOUBLE_EQ(c.B_1_per_m, 0.01 * c.A_1_per_m);
  const HertzState s = HertzContact(c).AtForce(8e4);
  EXPECT_GT(s.b_m, 10.0 * s.a_m);
  try {
    HertzContact(1.0, -0.5);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("B_1_per_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WheelOnStraightRail(0.0, 0.0, 3.0), InputError);
  EXPECT_THROW(HertzContact(1.0, 1e11), InputError);
  EXPECT_THROW(HertzContact(1.0, 1.0).AtForce(-1.0), InputError);
  EXPECT_THROW(CombinedModulus({2.1e11, 0.7}, {}), InputError);
}

TEST(Hertz, VerificationChecksPass) {
  for (const auto& c : verification::HertzChecks()) {
    EXPECT_TRUE(c.Passed()) << c.name << ": " << c.computed << " vs " << c.expected;
  }
}

}  // namespace
}  // namespace rq::contact
