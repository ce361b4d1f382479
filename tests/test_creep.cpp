// tangential contact (core/contact/kalker.h, creep.h, fastsim.h): Kalker's table, the
// linear theory's conventions, Shen-Hedrick-Elkins saturation and FASTSIM against the
// printed table, closed forms of the discrete simplified theory and the Coulomb limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "core/contact/creep.h"
#include "core/contact/fastsim.h"
#include "core/contact/hertz.h"
#include "core/contact/kalker.h"
#include "core/types.h"
#include "core/verify.h"
#include "verification/contact_checks.h"

namespace rq::contact {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// rows of Kalker (1990) Table E.3 as printed (typed here again for the test, C11 C22 C23
// C33 at nu = 0, 0.25, 0.5); x is the table variable (a/b, or 2 - b/a for a > b).
struct PrintedRow {
  double a_over_b;
  double c[4][3];
};
const PrintedRow kPrinted[] = {
    {0.1, {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}, {6.42, 8.28, 11.7}}},
    {0.5, {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}, {1.74, 1.93, 2.22}}},
    {0.8, {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}, {1.34, 1.37, 1.42}}},
    {1.0, {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}}},
    {1.0 / 0.5, {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}, {0.958, 0.819, 0.650}}},
    {1.0 / 0.2, {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}, {0.828, 0.601, 0.341}}},
    {1.0 / 0.1, {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}, {0.795, 0.526, 0.228}}},
};

double Get(const KalkerCoefficients& k, int c) {
  return c == 0 ? k.c11 : c == 1 ? k.c22 : c == 2 ? k.c23 : k.c33;
}

TEST(Kalker, NodesEqualThePrintedTable) {
  const double nus[3] = {0.0, 0.25, 0.5};
  for (const PrintedRow& r : kPrinted) {
    for (int n = 0; n < 3; ++n) {
      const KalkerCoefficients k = KalkerCoefficientsAt(r.a_over_b, nus[n]);
      EXPECT_FALSE(k.outside_table);
      for (int c = 0; c < 4; ++c) {
        // the node value through 1 / (1 / C): 4 eps
        EXPECT_NEAR(Get(k, c) / r.c[c][n], 1.0, 4 * kEps)
            << "a/b " << r.a_over_b << " nu " << nus[n] << " C" << c;
      }
    }
  }
}

// at nu = 0 Kalker's C11 = C22 (the table says so at every node); the interpolation
// keeps it between nodes since both columns carry the same numbers.
TEST(Kalker, C11EqualsC22AtNuZero) {
  for (double x = 0.1; x <= 10.0; x *= 1.07) {
    const KalkerCoefficients k = KalkerCoefficientsAt(x, 0.0);
    EXPECT_DOUBLE_EQ(k.c11, k.c22) << x;
  }
}

// between two nodes the monotone cubic stays between the node values (every column of
// the table is monotone in x), at each nu node; and the interpolant at the midpoints
// against an independent 4-point Lagrange cubic through the neighbouring nodes: the
// spread of two cubic interpolants, reported as the interpolation uncertainty.
TEST(Kalker, BetweenNodesLiesBetweenNeighbours) {
  const double nus[3] = {0.0, 0.25, 0.5};
  for (int n = 0; n < 3; ++n) {
    for (int i = 0; i < 18; ++i) {
      const double x0 = 0.1 * (i + 1), x1 = x0 + 0.1;
      auto ab = [](double x) { return x <= 1.0 ? x : 1.0 / (2.0 - x); };
      const KalkerCoefficients k0 = KalkerCoefficientsAt(ab(x0), nus[n]);
      const KalkerCoefficients k1 = KalkerCoefficientsAt(ab(x1), nus[n]);
      for (int s = 1; s < 10; ++s) {
        const KalkerCoefficients k = KalkerCoefficientsAt(ab(x0 + 0.01 * s), nus[n]);
        for (int c = 0; c < 4; ++c) {
          const double lo = std::min(Get(k0, c), Get(k1, c)), hi = std::max(Get(k0, c), Get(k1, c));
          EXPECT_GE(Get(k, c), lo * (1 - 4 * kEps)) << "x " << x0 + 0.01 * s << " C" << c;
          EXPECT_LE(Get(k, c), hi * (1 + 4 * kEps)) << "x " << x0 + 0.01 * s << " C" << c;
        }
      }
    }
  }
  double worst = 0.0, worst_x = 0.0;
  int worst_c = 0;
  auto ab = [](double x) { return x <= 1.0 ? x : 1.0 / (2.0 - x); };
  for (int i = 1; i < 17; ++i) {
    const double xm = 0.1 * (i + 1) + 0.05;
    double y[4][4];
    for (int j = 0; j < 4; ++j) {
      const KalkerCoefficients k = KalkerCoefficientsAt(ab(0.1 * (i + j)), 0.25);
      for (int c = 0; c < 4; ++c) y[c][j] = Get(k, c);
    }
    const KalkerCoefficients km = KalkerCoefficientsAt(ab(xm), 0.25);
    for (int c = 0; c < 4; ++c) {
      const double lagrange = (-y[c][0] + 9 * y[c][1] + 9 * y[c][2] - y[c][3]) / 16.0;
      const double d = std::abs(Get(km, c) / lagrange - 1.0);
      if (d > worst) worst = d, worst_x = xm, worst_c = c;
    }
  }
  std::printf("  monotone cubic vs 4-point Lagrange at the midpoints (nu = 0.25): largest "
              "spread %.2e (x = %.2f, column %d)\n", worst, worst_x, worst_c);
  // reported, not asserted: where the table curves hard (b/a 0.3 .. 0.1, C23 grows from
  // 3.79 to 12.2) two cubics through the same nodes differ by a few per cent; that is
  // the table's own resolution there, not an error of either interpolant.
}

// outside the table: flagged, continuous at the edge, and following Kalker's g -> 0
// trends (C33 ~ 1/g for a/b -> 0; C11 ~ 1/(g ln) for b/a -> 0).
TEST(Kalker, OutsideTheTable) {
  const KalkerCoefficients edge = KalkerCoefficientsAt(0.1, 0.3);
  const KalkerCoefficients in = KalkerCoefficientsAt(0.1 * (1 - 1e-9), 0.3);
  EXPECT_TRUE(in.outside_table);
  EXPECT_NEAR(in.c33 / edge.c33, 1.0, 1e-8);
  EXPECT_NEAR(in.c23 / edge.c23, 1.0, 1e-8);
  const KalkerCoefficients half = KalkerCoefficientsAt(0.05, 0.3);
  EXPECT_NEAR(half.c33 / edge.c33, 2.0, 1e-12);  // pi^2 / (16 (1 - nu) g) scaled
  EXPECT_DOUBLE_EQ(half.c11, edge.c11);          // constant asymptote
  const KalkerCoefficients far = KalkerCoefficientsAt(20.0, 0.3);
  EXPECT_TRUE(far.outside_table);
  EXPECT_GT(far.c11, KalkerCoefficientsAt(10.0, 0.3).c11);
  EXPECT_DOUBLE_EQ(far.c33, KalkerCoefficientsAt(10.0, 0.3).c33);  // clamped
  EXPECT_THROW(KalkerCoefficientsAt(0.0, 0.3), InputError);
  EXPECT_THROW(KalkerCoefficientsAt(1.0, 0.6), InputError);
}

TEST(Kalker, CombinedShearSteel) {
  const ShearPair p = CombinedShear();
  EXPECT_NEAR(p.shear_modulus_Pa / (2.1e11 / 2.6), 1.0, 4 * kEps);
  EXPECT_NEAR(p.poisson, 0.3, 4 * kEps);
}

// a wheel r = 0.43 m on a 0.3 m crown under 70 kN, mu = 0.3, steel.
CreepInput Base() {
  const HertzState h = HertzContact(WheelOnStraightRail(0.43, 0.0, 1.0 / 0.3)).AtForce(7e4);
  CreepInput in;
  in.a_m = h.a_m;
  in.b_m = h.b_m;
  in.normal_force_N = 7e4;
  in.friction = 0.3;
  return in;
}

// the linear theory's formulas and signs, term by term.
TEST(Creep, LinearTheoryConvention) {
  CreepInput in = Base();
  const KalkerCoefficients k = KalkerCoefficientsAt(in.a_m / in.b_m, in.poisson);
  const double G = in.shear_modulus_Pa, c = std::sqrt(in.a_m * in.b_m);
  in.xi_x = 1e-3;
  CreepResult r = LinearCreep(in);
  EXPECT_NEAR(r.fx_N / (-G * c * c * k.c11 * 1e-3), 1.0, 4 * kEps);
  EXPECT_EQ(r.fy_N, 0.0);
  in.xi_x = 0.0;
  in.xi_y = 1e-3;
  r = LinearCreep(in);
  EXPECT_LT(r.fy_N, 0.0);  // force opposes the creepage
  EXPECT_GT(r.mz_Nm, 0.0);  // + G c^3 C23 xi_y
  in.xi_y = 0.0;
  in.phi_1_per_m = 0.1;
  r = LinearCreep(in);
  EXPECT_NEAR(r.fy_N / (-G * c * c * c * k.c23 * 0.1), 1.0, 4 * kEps);
  EXPECT_NEAR(r.mz_Nm / (-G * c * c * c * c * k.c33 * 0.1), 1.0, 4 * kEps);
  in.normal_force_N = 0.0;  // wheel lifted: nothing (seed §3.1)
  r = LinearCreep(in);
  EXPECT_EQ(r.fy_N, 0.0);
  EXPECT_EQ(r.mz_Nm, 0.0);
}

TEST(Creep, ShenHedrickElkinsLimits) {
  // small beta: eps = 1 - beta / 3 + beta^2 / 27
  for (double beta : {1e-9, 1e-6, 1e-3}) {
    EXPECT_NEAR(ShenHedrickElkinsFactor(beta), 1.0 - beta / 3.0, beta * beta / 27.0 + kEps);
  }
  // continuity of eps and of the saturated force beta * eps (value and slope) at 3
  const double h = 1e-6;
  EXPECT_NEAR(ShenHedrickElkinsFactor(3.0), 1.0 / 3.0, kEps);
  const double below = (3.0 - h) * ShenHedrickElkinsFactor(3.0 - h);
  const double above = (3.0 + h) * ShenHedrickElkinsFactor(3.0 + h);
  EXPECT_NEAR(below, 1.0, h * h);  // slope 0 on both sides; curvature (2/9) h^2 / 2 below
  EXPECT_NEAR(above, 1.0, 4 * kEps);
  // beta = 100 in the forces: |F| = mu N within 1e-3 (exactly, by the 1/beta branch)
  CreepInput in = Base();
  in.xi_x = 1.0;
  const double per_unit = std::hypot(LinearCreep(in).fx_N, LinearCreep(in).fy_N);
  in.xi_x = 0.6 * 100.0 * 2.1e4 / per_unit;
  in.xi_y = 0.8 * 100.0 * 2.1e4 / per_unit * KalkerCoefficientsAt(in.a_m / in.b_m, 0.3).c11 /
            KalkerCoefficientsAt(in.a_m / in.b_m, 0.3).c22;
  const CreepResult r = ShenHedrickElkinsCreep(in);
  EXPECT_NEAR(std::hypot(r.fx_N, r.fy_N) / 2.1e4, 1.0, 1e-3);
  EXPECT_NEAR(r.fy_N / r.fx_N, 0.8 / 0.6, 1e-12);  // direction kept
  // small creepage: ratio to linear -> 1
  in.xi_x = 1e-9;
  in.xi_y = 0.0;
  EXPECT_NEAR(ShenHedrickElkinsCreep(in).fx_N / LinearCreep(in).fx_N, 1.0, 1e-6);
}

// Polach (1999) in beta: eps_p = (pi/4) beta; small beta -> 1 - (2/3) eps_p^2; the series
// branch (eps_p < 1e-4) meets the closed form; large beta -> mu N; monotone saturated force.
TEST(Creep, PolachLimits) {
  for (double beta : {1e-9, 1e-6, 1e-3}) {
    const double e = 0.25 * kPi * beta;
    EXPECT_NEAR(PolachFactor(beta), 1.0 - 2.0 / 3.0 * e * e, e * e * e * e + kEps) << beta;
  }
  const double b0 = 4e-4 / kPi;  // eps_p = 1e-4, the branch point
  const double closed = [&] {
    const double e = 0.25 * kPi * b0 * (1 + 1e-12);
    return (2.0 / kPi) * (e / (1.0 + e * e) + std::atan(e)) / (b0 * (1 + 1e-12));
  }();
  // the closed form there is a sum of two O(eps_p) terms divided by O(beta), no
  // cancellation: good to a few eps; the series' truncation is O(eps_p^4) = 1e-16
  EXPECT_NEAR(PolachFactor(b0 * (1 - 1e-12)) / closed, 1.0, 8 * kEps);
  CreepInput in = Base();
  in.xi_x = 1.0;
  const double per_unit = -LinearCreep(in).fx_N;
  in.xi_x = 100.0 * 2.1e4 / per_unit;
  // at eps_p = 78.5: F / (mu N) = 1 - (2/pi)(atan tail - eps/(1+eps^2)) = 1 - O(eps^-3)
  EXPECT_NEAR(-PolachCreep(in).fx_N / 2.1e4, 1.0, 1e-3);
  double previous = 0.0;
  for (double beta = 0.01; beta < 50.0; beta *= 1.3) {
    const double f = beta * PolachFactor(beta);
    EXPECT_GT(f, previous);
    EXPECT_LE(f, 1.0);
    previous = f;
  }
  in.xi_x = 1e-9;
  EXPECT_NEAR(CreepForces(in, CreepModel::kPolach).fx_N / LinearCreep(in).fx_N, 1.0, 1e-6);
}

// FASTSIM at small creepage: the simplified theory with L1, L2, L3 gives Kalker's
// linear Fx, Fy; on the grid, the element-centre sums are exact in x for the linear
// traction of xi and leave the midpoint rule in y, whose error on int (1 - t^2) dt is
// exactly 1 / (2 ny^2) relative. for spin the traction is quadratic in x: the x-sum
// gains 1 / (2 nx^2), the y-sum is that of the midpoint rule on (1 - t^2)^{3/2} vs
// 3 pi / 8, computed here directly.
TEST(Fastsim, SmallCreepageIsTheLinearSimplifiedTheory) {
  const CreepInput base = Base();
  for (int n : {10, 40}) {
    FastsimOptions o;
    o.n_strips = n;
    o.n_elements = n + 7;
    const double factor_xi = 1.0 + 1.0 / (2.0 * n * n);
    CreepInput in = base;
    in.xi_x = 1e-8;
    EXPECT_NEAR(Fastsim(in, o).fx_N / LinearCreep(in).fx_N, factor_xi, 1e-12) << n;
    in.xi_x = 0.0;
    in.xi_y = -1e-8;
    EXPECT_NEAR(Fastsim(in, o).fy_N / LinearCreep(in).fy_N, factor_xi, 1e-12) << n;
    in.xi_y = 0.0;
    in.phi_1_per_m = 1e-6;
    double ysum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = -1.0 + (i + 0.5) * 2.0 / n;
      ysum += std::pow(1.0 - t * t, 1.5) * 2.0 / n;
    }
    const double factor_spin =
        (1.0 + 1.0 / (2.0 * o.n_elements * o.n_elements)) * ysum / (3.0 * kPi / 8.0);
    const CreepResult f = Fastsim(in, o);
    EXPECT_NEAR(f.fy_N / LinearCreep(in).fy_N, factor_spin, 1e-12) << n;
    EXPECT_EQ(f.slip_area_fraction, 0.0);
  }
}

// independent answer at finite creepage: for pure longitudinal creep the simplified
// theory splits into strips y = b eta of half-length l = a sqrt(1 - eta^2): the traction
// grows as k l (1 - xi) (k = xi_x / L1, x = l xi) from the leading edge until it meets the
// bound g0 s(xi) (s = sqrt(1 - xi^2) Hertzian, 1 - xi^2 parabolic; g0 = mu p0 s(eta)), and
// stays on the bound behind (its slope is never below the bound's there). the meeting
// point is closed-form, xi_c = (r^2 - 1)/(r^2 + 1) or r - 1 with r = k l / g0, and so is
// each strip's force; only the eta integral is numerical (midpoint, 100 000 points: the
// integrand's sqrt edges leave ~h^{3/2} ~ 1e-7).
double StripSolution(const CreepInput& in, TractionBound bound) {
  const double k = in.xi_x / FastsimFlexibilities(in).L1;
  const double a = in.a_m, b = in.b_m, n_force = in.normal_force_N, mu = in.friction;
  const bool hz = bound == TractionBound::kHertzian;
  const double p0 = hz ? 3 * n_force / (2 * kPi * a * b) : 2 * n_force / (kPi * a * b);
  const int n = 100000;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const double eta = -1.0 + (i + 0.5) * 2.0 / n;
    const double l = a * std::sqrt(1.0 - eta * eta);
    const double g0 = mu * p0 * (hz ? std::sqrt(1.0 - eta * eta) : 1.0 - eta * eta);
    const double r = k * l / g0;
    double xc, slip;
    if (hz) {
      xc = (r * r - 1.0) / (r * r + 1.0);
      slip = g0 * l * (0.5 * (xc * std::sqrt(1.0 - xc * xc) + std::asin(xc)) + kPi / 4.0);
    } else {
      xc = std::clamp(r - 1.0, -1.0, 1.0);
      slip = g0 * l * (xc - xc * xc * xc / 3.0 + 2.0 / 3.0);
    }
    const double adhesion = k * l * l * (1.0 - xc) * (1.0 - xc) / 2.0;
    total += (adhesion + slip) * (2.0 / n);
  }
  return -total * b;
}

// Polach's closed form is this strip solution with the Hertzian bound (his kA = kS = 1);
// FASTSIM converges to it on refinement, at least at first order (the traction has a
// kink at the adhesion-slip boundary): the error on 160 x 160 is at most 1/4 of 40 x 40.
TEST(Fastsim, ConvergesToTheStripSolution) {
  CreepInput in = Base();
  in.xi_x = 1.0;
  const double per_unit = -LinearCreep(in).fx_N;
  for (double beta : {0.5, 1.0, 3.0}) {
    in.xi_x = beta * 2.1e4 / per_unit;
    const double hertz = StripSolution(in, TractionBound::kHertzian);
    EXPECT_NEAR(PolachCreep(in).fx_N / hertz, 1.0, 1e-6) << beta;
    for (TractionBound bound : {TractionBound::kHertzian, TractionBound::kParabolic}) {
      const double ref = bound == TractionBound::kHertzian ? hertz : StripSolution(in, bound);
      double err[2];
      int idx = 0;
      for (int n : {40, 160}) {
        FastsimOptions o;
        o.n_strips = o.n_elements = n;
        o.bound = bound;
        err[idx++] = std::abs(Fastsim(in, o).fx_N / ref - 1.0);
      }
      std::printf("  beta %.1f, %s bound: strip solution -Fx/(mu N) = %.6f; FASTSIM error "
                  "40x40 %.2e, 160x160 %.2e\n",
                  beta, bound == TractionBound::kHertzian ? "Hertzian" : "parabolic",
                  -ref / 2.1e4, err[0], err[1]);
      EXPECT_LE(err[1], 0.25 * err[0] + 1e-9) << beta;
    }
  }
}

TEST(Fastsim, FullSlipIsCoulomb) {
  for (TractionBound bound : {TractionBound::kHertzian, TractionBound::kParabolic}) {
    FastsimOptions o;
    o.bound = bound;
    CreepInput in = Base();
    in.xi_x = 0.5;
    CreepResult r = Fastsim(in, o);
    // every element slides along -x at mu p: the sum is mu N (normalised), rounding only
    EXPECT_NEAR(-r.fx_N / 2.1e4, 1.0, 1e-12);
    EXPECT_EQ(r.slip_area_fraction, 1.0);
    in.xi_x = 0.3;
    in.xi_y = 0.4;
    r = Fastsim(in, o);
    // at xi ~ 0.5 the trial increments dwarf the bound except in the first element of
    // each strip; direction (L1 xi_y / (L2 xi_x)) not asserted, magnitude within 1e-3
    EXPECT_NEAR(std::hypot(r.fx_N, r.fy_N) / 2.1e4, 1.0, 1e-3);
  }
}

// pure spin: Fy has the sign of -phi (Kalker's linear theory Fy = -G c^3 C23 phi) at
// every spin; at large spin the slip field turns around the centre and Fy falls off.
TEST(Fastsim, PureSpinLateralForceSign) {
  CreepInput in = Base();
  for (double phi : {1e-3, 0.1, 1.0, 10.0}) {
    in.phi_1_per_m = phi;
    EXPECT_LT(Fastsim(in).fy_N, 0.0) << phi;
    EXPECT_LT(LinearCreep(in).fy_N, 0.0) << phi;
    in.phi_1_per_m = -phi;
    EXPECT_GT(Fastsim(in).fy_N, 0.0) << phi;
  }
}

// the known discrepancies, printed and not asserted: FASTSIM against Shen-Hedrick-Elkins
// along a longitudinal creep curve; the simplified theory's Mz from xi_y, (3 pi / 32)
// G a^2 b C22 xi_y, against Kalker's G c^3 C23 xi_y; grid convergence.
TEST(Fastsim, ReportedDiscrepancies) {
  CreepInput in = Base();
  in.xi_x = 1.0;
  const double per_unit = -LinearCreep(in).fx_N;
  std::printf("  beta_lin   SHE/(muN)   Polach/(muN)   FASTSIM/(muN)   FASTSIM/SHE\n");
  for (double beta : {0.25, 0.5, 1.0, 2.0, 3.0, 5.0}) {
    in.xi_x = beta * 2.1e4 / per_unit;
    const double s = -ShenHedrickElkinsCreep(in).fx_N / 2.1e4, f = -Fastsim(in).fx_N / 2.1e4;
    const double p = -PolachCreep(in).fx_N / 2.1e4;
    std::printf("  %8.2f   %9.5f   %12.5f   %13.5f   %11.5f\n", beta, s, p, f, f / s);
    EXPECT_LE(f, 1.0 + 1e-12);
  }
  in.xi_x = 0.0;
  in.xi_y = 1e-8;
  std::printf("  Mz from xi_y: FASTSIM / linear = %.4f\n", Fastsim(in).mz_Nm / LinearCreep(in).mz_Nm);
  in.xi_y = 0.0;
  in.xi_x = 2.1e4 / per_unit;
  double previous = 0.0;
  for (int n : {10, 20, 40, 80, 160}) {
    FastsimOptions o;
    o.n_strips = o.n_elements = n;
    const double f = Fastsim(in, o).fx_N;
    std::printf("  grid %3d x %3d: Fx = %.3f N (change %.3e)\n", n, n, f,
                previous == 0.0 ? 0.0 : f / previous - 1.0);
    previous = f;
  }
}

TEST(Creep, DispatchAndRefusals) {
  CreepInput in = Base();
  in.xi_x = 2e-3;
  in.xi_y = -1e-3;
  in.phi_1_per_m = 0.2;
  EXPECT_EQ(CreepForces(in, CreepModel::kLinear).fx_N, LinearCreep(in).fx_N);
  EXPECT_EQ(CreepForces(in, CreepModel::kShenHedrickElkins).fy_N, ShenHedrickElkinsCreep(in).fy_N);
  EXPECT_EQ(CreepForces(in, CreepModel::kFastsim).mz_Nm, Fastsim(in).mz_Nm);
  in.a_m = -1.0;
  try {
    LinearCreep(in);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a_m = -1"), std::string::npos) << e.what();
  }
  in = Base();
  in.friction = -0.1;
  EXPECT_THROW(ShenHedrickElkinsCreep(in), InputError);
  in = Base();
  FastsimOptions o;
  o.n_strips = 1;
  EXPECT_THROW(Fastsim(in, o), InputError);
  in.normal_force_N = 0.0;
  in.xi_x = 0.1;
  EXPECT_EQ(Fastsim(in).fx_N, 0.0);
}

TEST(Creep, VerificationChecksPass) {
  for (const auto& c : verification::ContactChecks()) {
    EXPECT_TRUE(c.Passed()) << c.name << ": " << c.computed << " vs " << c.expected;
  }
}

}  // namespace
}  // namespace rq::contact
