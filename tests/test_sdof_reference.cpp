// tests of verification/sdof_reference: the piecewise closed-form answer of seed §6.1.
// every expected value here is computed by the test itself (textbook formulas, an RK4
// integration, identities); none is read back from the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/verify.h"
#include "verification/sdof_reference.h"

namespace rq {
namespace {

constexpr double kSdofEps = std::numeric_limits<double>::epsilon();  // 2.2e-16

// the seed §6.1 numbers, written out here rather than taken from SeedSdofProblem.
SdofProblem Paper(bool contact) {
  SdofProblem p;
  p.omega_rad_s = 2.0 * std::numbers::pi / 10.0;
  p.damping_ratio = 0.1;
  p.gravity_N = 9.8;
  p.contact = contact;
  p.stiffness_N_per_m = 5e3;
  p.gap_m = 0.03;
  return p;
}

// the right-hand side f(x) of x'' + 2 zeta w x' + w^2 x = f(x).
long double Force(const SdofProblem& p, long double x) {
  long double f = p.gravity_N;
  if (p.contact && x > p.gap_m) f -= (long double)p.stiffness_N_per_m * (x - p.gap_m);
  return f;
}

struct Case {
  std::string name;
  SdofProblem problem;
  double t_end_s;
};

// problems covering every branch of the closed form: underdamped, critical, overdamped
// and zero stiffness, starting at rest, moving, inside the contact and at the gap.
std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"paper contact from rest", Paper(true), 10.0});
  cases.push_back({"paper free from rest", Paper(false), 10.0});
  SdofProblem p = Paper(true);
  p.x0_m = -0.05;
  p.v0_m_s = 0.8;
  cases.push_back({"paper contact moving start", p, 5.0});
  p = Paper(true);
  p.x0_m = 0.04;
  p.v0_m_s = -0.3;
  cases.push_back({"start inside contact", p, 5.0});
  p = Paper(true);
  p.x0_m = 0.03;
  cases.push_back({"start at the gap at rest", p, 5.0});
  p = Paper(true);
  p.damping_ratio = 0.0;
  cases.push_back({"undamped contact", p, 5.0});
  p = Paper(true);
  p.damping_ratio = 1.0;  // critical free phase, underdamped contact phase
  p.v0_m_s = 0.5;
  cases.push_back({"critical free phase", p, 5.0});
  p = Paper(true);
  p.damping_ratio = 200.0;  // overdamped in both phases (contact zeta = 1.78)
  p.v0_m_s = 2.0;
  cases.push_back({"overdamped both phases", p, 5.0});
  p = Paper(true);
  p.damping_ratio = std::sqrt(p.omega_rad_s * p.omega_rad_s + p.stiffness_N_per_m) /
                    p.omega_rad_s;  // contact phase critical up to rounding
  p.v0_m_s = 2.0;
  cases.push_back({"near-critical contact phase", p, 5.0});
  p = Paper(true);
  p.omega_rad_s = 0.0;  // free fall between bounces on an undamped spring
  p.x0_m = -0.1;
  cases.push_back({"zero free stiffness", p, 5.0});
  return cases;
}

// sample times: a uniform grid plus points close to every switch.
std::vector<double> SampleTimes(const SdofReference& ref, int n) {
  std::vector<double> t;
  for (int i = 0; i <= n; ++i) t.push_back(ref.t_end_s() * i / n);
  for (double ts : ref.switch_times()) {
    for (double d : {-1e-6, -1e-9, 1e-9, 1e-6}) {
      if (ts + d >= 0.0 && ts + d <= ref.t_end_s()) t.push_back(ts + d);
    }
  }
  std::sort(t.begin(), t.end());
  return t;
}

void ExpectInputError(const SdofProblem& p, double t_end, const std::string& needle) {
  try {
    SdofReference ref(p, t_end);
    ADD_FAILURE() << "no InputError for " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SdofReference, RejectsBadInputWithAMessageNamingTheField) {
  SdofProblem p = Paper(true);
  p.omega_rad_s = -1.0;
  ExpectInputError(p, 1.0, "SdofProblem.omega_rad_s: expected a finite value >= 0, got -1");
  p = Paper(true);
  p.damping_ratio = -0.1;
  ExpectInputError(p, 1.0, "SdofProblem.damping_ratio: expected a finite value >= 0");
  p = Paper(true);
  p.stiffness_N_per_m = -5.0;
  ExpectInputError(p, 1.0, "SdofProblem.stiffness_N_per_m: expected a finite value >= 0");
  p = Paper(true);
  p.gravity_N = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(p, 1.0, "SdofProblem.gravity_N: expected a finite value, got nan");
  p = Paper(true);
  p.gap_m = std::numeric_limits<double>::infinity();
  ExpectInputError(p, 1.0, "SdofProblem.gap_m");
  p = Paper(true);
  p.x0_m = std::numeric_limits<double>::infinity();
  ExpectInputError(p, 1.0, "SdofProblem.x0_m");
  ExpectInputError(Paper(true), 0.0, "t_end_s: expected a finite value > 0, got 0");

  const SdofReference ref(Paper(true), 1.0);
  EXPECT_THROW(ref.x(-1e-3), InputError);
  EXPECT_THROW(ref.x(1.1), InputError);
  EXPECT_NO_THROW(ref.x(1.0 + 1e-12));  // grids that overshoot t_end by rounding
  try {
    ref.v(2.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t = 2 s outside the solved interval [0, 1] s"),
              std::string::npos)
        << e.what();
  }
}

TEST(SdofReference, StartsFromTheGivenState) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SdofReference ref(c.problem, c.t_end_s);
    // one rounding of a long double sum (x_p + (x0 - x_p)), |x_p| <= 25 m.
    EXPECT_NEAR(ref.x(0.0), c.problem.x0_m, 4 * kSdofEps * std::max(std::abs(c.problem.x0_m), 1.0));
    EXPECT_NEAR(ref.v(0.0), c.problem.v0_m_s, 4 * kSdofEps * std::max(std::abs(c.problem.v0_m_s), 1.0));
  }
}

// identity: x'' + 2 zeta w x' + w^2 x - f(x) = 0 with x, x', x'' all from the reference.
// x'' is propagated in closed form from its own initial value, not computed from the
// equation, so the residual tests the algebra of every phase.
// tolerance: x, x', x'' are each rounded to double (relative kSdofEps / 2) and carry a
// long double error far below that; the residual is a sum of terms each at most
// S = |x''| + c|x'| + (w^2 + K)|x| + |g| + K G, so |r| <= 4 kSdofEps S with margin 2.
TEST(SdofReference, SatisfiesTheEquationOfMotion) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SdofProblem& p = c.problem;
    const SdofReference ref(p, c.t_end_s);
    const long double w = p.omega_rad_s, cd = 2.0L * p.damping_ratio * w;
    const long double kc = p.contact ? p.stiffness_N_per_m : 0.0;
    for (double t : SampleTimes(ref, 4000)) {
      const SdofReference::State s = ref.state(t);
      const long double r = s.a_m_s2 + cd * s.v_m_s + w * w * s.x_m - Force(p, s.x_m);
      const long double scale = std::abs(s.a_m_s2) + cd * std::abs(s.v_m_s) +
                                (w * w + kc) * std::abs(s.x_m) + std::abs(p.gravity_N) +
                                kc * std::abs(p.gap_m);
      ASSERT_LE(std::abs(r), 4 * kSdofEps * scale) << "t = " << t;
    }
  }
}

// central differences of x and x' against x' and x''.
// x - FD(x): truncation h^2/6 max|x'''|, x''' = -c x'' - k x' <= c A + k_max V (A, V the
// largest |x''|, |x'|); rounding of x to double gives kSdofEps X / h (X = max |x|, margin 2).
// x'' - FD(x'): truncation h^2/6 (c J + k_max A), rounding kSdofEps V / h; skipped within 2h
// of a switch, where x''' jumps by K x' and the central difference is only O(h).
// A, V, X are maxima over the sample grid, which can miss the true maxima between
// samples, and the truncation bound is attained where |x''| peaks (x'''' = -k x'' there):
// the truncation terms carry a factor 2 for that.
TEST(SdofReference, FiniteDifferencesOfXAndVMatchVAndA) {
  const double h = 1e-6;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SdofProblem& p = c.problem;
    const SdofReference ref(p, c.t_end_s);
    const double cd = 2.0 * p.damping_ratio * p.omega_rad_s;
    const double kmax = p.omega_rad_s * p.omega_rad_s + (p.contact ? p.stiffness_N_per_m : 0.0);
    std::vector<double> t = SampleTimes(ref, 2000);
    double xm = 0.0, vm = 0.0, am = 0.0;
    for (double ti : t) {
      const SdofReference::State s = ref.state(ti);
      xm = std::max(xm, std::abs(s.x_m));
      vm = std::max(vm, std::abs(s.v_m_s));
      am = std::max(am, std::abs(s.a_m_s2));
    }
    const double jm = cd * am + kmax * vm;
    const double tol_v = 2 * h * h / 6 * jm + 2 * kSdofEps * xm / h;
    const double tol_a = 2 * h * h / 6 * (cd * jm + kmax * am) + 2 * kSdofEps * vm / h;
    for (double ti : t) {
      if (ti - h < 0.0 || ti + h > ref.t_end_s()) continue;
      const double dx = (ref.x(ti + h) - ref.x(ti - h)) / (2 * h);
      ASSERT_NEAR(dx, ref.v(ti), tol_v) << "t = " << ti;
      bool near_switch = false;
      for (double ts : ref.switch_times()) near_switch |= std::abs(ti - ts) < 2 * h;
      if (near_switch) continue;
      const double dv = (ref.v(ti + h) - ref.v(ti - h)) / (2 * h);
      ASSERT_NEAR(dv, ref.a(ti), tol_a) << "t = " << ti;
    }
  }
}

// at each switch x = G, and x, x', x'' (the contact force is continuous: no damping in
// the spring) agree on both sides. t-, t+ are the doubles next to the switch time, so
// they lie in the two phases; between them x moves by |x'| 2 ulp(t) at most.
// elsewhere the phase flag agrees with the sign of x - G.
TEST(SdofReference, IsContinuousAtTheSwitchesAndSwitchesAtTheGap) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SdofProblem& p = c.problem;
    const SdofReference ref(p, c.t_end_s);
    if (!p.contact) {
      EXPECT_TRUE(ref.switch_times().empty());
    }
    const double kc = p.contact ? p.stiffness_N_per_m : 0.0;
    for (std::size_t i = 0; i < ref.switch_times().size(); ++i) {
      const double ts = ref.switch_times()[i];
      const double tm = std::nextafter(ts, 0.0), tp = std::nextafter(ts, 1e300);
      const double ulp_t = tp - ts;
      const SdofReference::State sm = ref.state(tm), s0 = ref.state(ts), sp = ref.state(tp);
      SCOPED_TRACE("switch " + std::to_string(i) + " at t = " + std::to_string(ts));
      ASSERT_NE(ref.in_contact(tm), ref.in_contact(tp));
      const double dx = 2 * std::abs(s0.v_m_s) * ulp_t + 4 * kSdofEps * std::abs(p.gap_m);
      EXPECT_NEAR(s0.x_m, p.gap_m, dx);
      EXPECT_NEAR(sm.x_m, p.gap_m, 2 * dx);
      EXPECT_NEAR(sp.x_m, p.gap_m, 2 * dx);
      const double a_scale = std::abs(p.gravity_N) + kc * std::abs(p.gap_m) +
                             std::abs(s0.a_m_s2) + (p.omega_rad_s * p.omega_rad_s + kc) *
                                                       std::abs(p.gap_m);
      EXPECT_NEAR(sp.v_m_s, sm.v_m_s, 4 * std::abs(s0.a_m_s2) * ulp_t + 4 * kSdofEps * std::abs(s0.v_m_s));
      EXPECT_NEAR(sp.a_m_s2, sm.a_m_s2, 4 * kSdofEps * a_scale + kc * dx);
      // onsets move into the spring, releases out of it.
      if (ref.in_contact(tp)) {
        EXPECT_GE(s0.v_m_s, 0.0);
      } else {
        EXPECT_LE(s0.v_m_s, 0.0);
      }
    }
    // no crossing missed on a dense grid: away from the gap by more than rounding, the
    // phase flag says on which side of it x is.
    const int n = 100000;
    for (int i = 0; i <= n; ++i) {
      const double t = c.t_end_s * i / n;
      const double d = ref.x(t) - p.gap_m;
      if (!p.contact || std::abs(d) < 1e-15) continue;
      ASSERT_EQ(ref.in_contact(t), d > 0.0) << "t = " << t << ", x - G = " << d;
    }
  }
}

// textbook step responses from rest, x_s = g / w^2 (Chopra, Dynamics of Structures,
// §4.3), written here in long double:
//   underdamped  x = x_s (1 - e^{-zeta w t} (cos w_d t + zeta/sqrt(1 - zeta^2) sin w_d t))
//                v = (g / w_d) e^{-zeta w t} sin w_d t
//   critical     x = x_s (1 - e^{-w t} (1 + w t)),   v = g t e^{-w t}
//   overdamped   x = x_s (1 - e^{-zeta w t} (cosh w* t + zeta/sqrt(zeta^2 - 1) sinh w* t))
//                v = (g / w*) e^{-zeta w t} sinh w* t,   w* = w sqrt(zeta^2 - 1)
//   w = 0        x = g t^2 / 2, v = g t
// tolerance: the reference rounds to double (kSdofEps / 2 of |x| <= 2 x_s); margin 4.
struct StepResponse {
  long double x, v;
};
StepResponse Textbook(long double w, long double zeta, long double g, long double t) {
  if (w == 0.0L) return {0.5L * g * t * t, g * t};
  const long double xs = g / (w * w), e = std::exp(-zeta * w * t);
  if (zeta < 1.0L) {
    const long double wd = w * std::sqrt(1.0L - zeta * zeta);
    return {xs * (1.0L - e * (std::cos(wd * t) +
                              zeta / std::sqrt(1.0L - zeta * zeta) * std::sin(wd * t))),
            g / wd * e * std::sin(wd * t)};
  }
  if (zeta == 1.0L) return {xs * (1.0L - e * (1.0L + w * t)), g * t * e};
  const long double ws = w * std::sqrt(zeta * zeta - 1.0L);
  return {xs * (1.0L - e * (std::cosh(ws * t) +
                            zeta / std::sqrt(zeta * zeta - 1.0L) * std::sinh(ws * t))),
          g / ws * e * std::sinh(ws * t)};
}

TEST(SdofReference, WithoutContactMatchesTheTextbookStepResponse) {
  struct Free {
    double omega, zeta;
  };
  const double w = 2.0 * std::numbers::pi / 10.0;
  for (Free f : {Free{w, 0.1}, Free{w, 0.0}, Free{w, 1.0}, Free{w, 2.0}, Free{0.0, 0.3}}) {
    SCOPED_TRACE("omega " + std::to_string(f.omega) + " zeta " + std::to_string(f.zeta));
    SdofProblem p = Paper(false);
    p.omega_rad_s = f.omega;
    p.damping_ratio = f.zeta;
    const double t_end = 30.0;
    const SdofReference ref(p, t_end);
    // scales of |x| and |v| over the run, from the textbook curve.
    long double xm = 0.0L, vm = 0.0L;
    for (int i = 0; i <= 3000; ++i) {
      const StepResponse s = Textbook(f.omega, f.zeta, p.gravity_N, t_end * i / 3000.0L);
      xm = std::max(xm, std::abs(s.x));
      vm = std::max(vm, std::abs(s.v));
    }
    for (int i = 0; i <= 3000; ++i) {
      const double t = t_end * i / 3000;
      const StepResponse s = Textbook(f.omega, f.zeta, p.gravity_N, t);
      ASSERT_NEAR(ref.x(t), (double)s.x, 4 * kSdofEps * (double)xm) << "t = " << t;
      ASSERT_NEAR(ref.v(t), (double)s.v, 4 * kSdofEps * (double)vm) << "t = " << t;
    }
  }
}

// the first contact onset from rest is where the textbook free response reaches G;
// found here by bisection of the textbook formula. tolerance: the double rounding of
// the switch time (kSdofEps / 2 relative), margin 4.
TEST(SdofReference, FirstOnsetIsWhereTheFreeResponseReachesTheGap) {
  const SdofProblem p = Paper(true);
  const SdofReference ref(p, 1.0);
  ASSERT_FALSE(ref.switch_times().empty());
  long double lo = 0.0L, hi = 0.5L;  // x(0.5 s) ~ 1.2 m > G
  for (int i = 0; i < 200; ++i) {
    const long double mid = 0.5L * (lo + hi);
    (Textbook(p.omega_rad_s, p.damping_ratio, p.gravity_N, mid).x > p.gap_m ? hi : lo) = mid;
  }
  EXPECT_NEAR(ref.switch_times()[0], (double)lo, 2 * kSdofEps * (double)lo);
}

// undamped with contact the energy
//   E = v^2/2 + w^2 x^2/2 - g x + K max(x - G, 0)^2 / 2
// is conserved. tolerance 1e-12 of the scale of its terms: the double rounding of x and
// v gives ~1e-16 of it and the long double restarts at ~100 switches ~1e-17, so 1e-12
// is loose by 1e3 yet far below any integration error a wrong phase would leave.
TEST(SdofReference, UndampedContactConservesEnergyOverManyBounces) {
  SdofProblem a = Paper(true);
  a.damping_ratio = 0.0;
  SdofProblem b = a;
  b.omega_rad_s = 0.0;
  b.x0_m = -0.02;
  b.v0_m_s = 0.4;
  for (const SdofProblem& p : {a, b}) {
    const double t_end = 20.0;
    const SdofReference ref(p, t_end);
    EXPECT_GE(ref.switch_times().size(), 100u);
    const long double w2 = (long double)p.omega_rad_s * p.omega_rad_s;
    auto energy = [&](long double x, long double v, long double* scale) {
      const long double pen = std::max(x - (long double)p.gap_m, 0.0L);
      const long double terms[] = {0.5L * v * v, 0.5L * w2 * x * x, -p.gravity_N * x,
                                   0.5L * p.stiffness_N_per_m * pen * pen};
      long double e = 0.0L;
      for (long double term : terms) {
        e += term;
        *scale = std::max(*scale, std::abs(term));
      }
      return e;
    };
    long double scale = 0.0L;
    const long double e0 = energy(p.x0_m, p.v0_m_s, &scale);
    std::vector<long double> e;
    for (double t : SampleTimes(ref, 20000)) e.push_back(energy(ref.x(t), ref.v(t), &scale));
    for (long double ei : e) ASSERT_LE(std::abs(ei - e0), 1e-12L * scale);
  }
}

// a graze much shorter than the scan step: undamped, starting at the contact static
// position x_c = (g + K G)/(w^2 + K) with x' = -A w_c, so x = x_c - A sin(w_c t) reaches
// down to x_c - A = G - delta. it leaves the spring at sin(w_c t1) = (x_c - G)/A and,
// for a free phase of ~1e-6 s where x'' = g - w^2 x ~ g - w^2 G, returns after
// -2 x'(t1) / (g - w^2 G) (relative correction ~ w^2 tau^2, ~1e-12). with delta < 0 the
// minimum stays above G and there is no switch at all.
// t1 tolerance: a position error of ~64 eps_ld x_c at the slope |x'(t1)| ~ 5e-6 m/s,
// plus the double rounding of t1.
TEST(SdofReference, FindsAGrazeShorterThanTheScanStep) {
  for (double delta : {1e-12, -1e-12}) {
    SCOPED_TRACE("delta = " + std::to_string(delta));
    SdofProblem p = Paper(true);
    p.damping_ratio = 0.0;
    const long double w2 = (long double)p.omega_rad_s * p.omega_rad_s;
    const long double k = w2 + p.stiffness_N_per_m, wc = std::sqrt(k);
    const long double xc = (p.gravity_N + (long double)p.stiffness_N_per_m * p.gap_m) / k;
    const long double amp = xc - p.gap_m + delta;
    p.x0_m = (double)xc;
    p.v0_m_s = (double)(-amp * wc);
    // the doubles x0, v0 are not exactly x_c, -A w_c: recompute the amplitude from them.
    const long double y0 = p.x0_m - xc, v0 = p.v0_m_s;
    const long double a_true = std::sqrt(y0 * y0 + v0 * v0 / k);
    const long double phase0 = std::atan2(y0 * wc, -v0);  // x - x_c = a sin(phase0 - wc t)
    const SdofReference ref(p, 0.03);  // the first minimum is at ~0.022 s
    if (delta < 0) {
      EXPECT_TRUE(ref.switch_times().empty());
      continue;
    }
    ASSERT_EQ(ref.switch_times().size(), 2u);
    const long double r = (xc - p.gap_m) / a_true;
    const long double t1 = (phase0 + std::asin(r)) / wc;
    const long double v1 = -a_true * wc * std::cos(phase0 - wc * t1);
    const long double tol = 64 * std::numeric_limits<long double>::epsilon() * xc /
                                std::abs(v1) + 4 * kSdofEps * t1;
    EXPECT_NEAR(ref.switch_times()[0], (double)t1, (double)tol);
    const long double tau = -2 * v1 / (p.gravity_N - w2 * p.gap_m);
    EXPECT_NEAR(ref.switch_times()[1] - ref.switch_times()[0], (double)tau, 1e-6 * (double)tau);
    std::cout << "  graze: leaves at " << std::setprecision(17) << ref.switch_times()[0]
              << " s for " << std::setprecision(6) << (double)tau << " s, x' = " << (double)v1
              << " m/s\n";
  }
}

// a high-accuracy numerical solution, independent of the reference: classical RK4 in
// long double with fixed steps h, the gap spring evaluated inside the right-hand side
// (no event location). the right-hand side is continuous with a kink at x = G, so a
// step straddling an onset integrates x'' with Simpson's rule over a kinked function:
// the local error in x' is <= K |x'| h^2 / 24, not h^5; the smooth parts are O(h^4).
// the error of the run with h/2 is therefore at most the difference between the runs
// with h and h/2 (for any order >= 1), so the tolerance is 2 max|x_h - x_{h/2}| plus
// the double rounding of the reference.
// a-priori size: a bounce cycle lasts >= 0.165 s (contact > pi/70.7 s, flight 2|x'|/g
// with |x'| >= 0.6 m/s over 2 s), so <= 26 kinks in 2 s, each leaving <= K|x'| h^2/24 in
// x' (|x'| at impact 0.77 m/s from rest, 1.48 m/s for the moving start) for <= 2 s:
// 26 * 5e3 * 0.77 * (2e-6)^2 / 24 * 2 = 3.3e-8 m (6.3e-8 m moving) for the coarse run.
// the tolerance is asserted below 2e-7 m so that the comparison keeps its teeth.
struct Rk4Run {
  std::vector<long double> x;      // at the sample times
  std::vector<long double> t_cross;  // x - G sign changes, linearly interpolated
  std::vector<long double> v_cross;
};
Rk4Run Rk4(const SdofProblem& p, long double h, long long n_steps, long long every) {
  const long double w = p.omega_rad_s, cd = 2.0L * p.damping_ratio * w;
  auto acc = [&](long double x, long double v) { return Force(p, x) - cd * v - w * w * x; };
  Rk4Run run;
  long double x = p.x0_m, v = p.v0_m_s;
  run.x.push_back(x);
  for (long long n = 0; n < n_steps; ++n) {
    const long double k1x = v, k1v = acc(x, v);
    const long double k2x = v + 0.5L * h * k1v, k2v = acc(x + 0.5L * h * k1x, k2x);
    const long double k3x = v + 0.5L * h * k2v, k3v = acc(x + 0.5L * h * k2x, k3x);
    const long double k4x = v + h * k3v, k4v = acc(x + h * k3x, k4x);
    const long double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const long double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if ((x - p.gap_m > 0) != (xn - p.gap_m > 0)) {
      const long double theta = (p.gap_m - x) / (xn - x);
      run.t_cross.push_back((n + theta) * h);
      run.v_cross.push_back(v + theta * (vn - v));
    }
    x = xn;
    v = vn;
    if ((n + 1) % every == 0) run.x.push_back(x);
  }
  return run;
}

TEST(SdofReference, AgreesWithAFineRk4Integration) {
  SdofProblem moving = Paper(true);
  moving.x0_m = -0.05;
  moving.v0_m_s = 0.8;
  for (const SdofProblem& p : {Paper(true), moving}) {
    const double t_end = 2.0, dt_sample = 0.01;
    const long double h = 2e-6L;
    const long long n = std::llround(t_end / h), every = std::llround(dt_sample / h);
    const Rk4Run coarse = Rk4(p, h, n, every);
    const Rk4Run fine = Rk4(p, h / 2, 2 * n, 2 * every);
    ASSERT_EQ(coarse.x.size(), fine.x.size());
    long double diff = 0.0L;
    for (std::size_t i = 0; i < fine.x.size(); ++i) {
      diff = std::max(diff, std::abs(coarse.x[i] - fine.x[i]));
    }
    const double tol = 2 * (double)diff + 4 * kSdofEps * 0.05;
    std::cout << "  rk4 h = " << (double)h << " s vs h/2: max |dx| = " << (double)diff
              << " m, tolerance " << tol << " m\n";
    ASSERT_LT(tol, 2e-7);
    const SdofReference ref(p, t_end);
    for (std::size_t i = 0; i < fine.x.size(); ++i) {
      const double t = (double)(i * (long double)dt_sample);
      ASSERT_NEAR(ref.x(t), (double)fine.x[i], tol) << "t = " << t;
    }
    // switch times: an error dx of x shifts a crossing by dx / |x'|; the linear
    // interpolation between steps adds <= (h/2)^2 |x''| / (8 |x'|), |x''| <= K 0.03 + g:
    // an impact at |x'| < 2 m/s penetrates p <= (g + sqrt(g^2 + K x'^2)) / K < 0.03 m.
    ASSERT_EQ(ref.switch_times().size(), fine.t_cross.size());
    for (std::size_t i = 0; i < fine.t_cross.size(); ++i) {
      const long double vs = std::abs(fine.v_cross[i]);
      const long double amax = p.stiffness_N_per_m * 0.03 + p.gravity_N;
      const double tol_t = (double)((tol + h * h / 4 * amax / 8) / vs);
      EXPECT_NEAR(ref.switch_times()[i], (double)fine.t_cross[i], tol_t) << "switch " << i;
    }
  }
}

// with damping the bounces die out and the mass settles in the spring at
// x_c = (g + K G) / (w^2 + K) > G. after the last onset (x = G, velocity v_s) the
// contact phase is a free vibration about x_c: |x - x_c| <= A e^{-zeta w (t - t_s)},
// A = sqrt(y0^2 + ((v_s + zeta w y0) / w_c)^2), y0 = G - x_c, w_c the damped frequency.
TEST(SdofReference, PaperCaseSettlesInContact) {
  const SdofProblem p = Paper(true);
  const double t_end = 200.0;
  const SdofReference ref(p, t_end);
  ASSERT_FALSE(ref.switch_times().empty());
  const double ts = ref.switch_times().back();
  EXPECT_LT(ts, 150.0);
  EXPECT_TRUE(ref.in_contact(t_end));
  const long double w2 = (long double)p.omega_rad_s * p.omega_rad_s, k = w2 + p.stiffness_N_per_m;
  const long double xc = (p.gravity_N + (long double)p.stiffness_N_per_m * p.gap_m) / k;
  const long double a = p.damping_ratio * p.omega_rad_s, wc = std::sqrt(k - a * a);
  const long double y0 = p.gap_m - xc, vs = ref.v(ts);
  const long double amp = std::sqrt(y0 * y0 + std::pow((vs + a * y0) / wc, 2));
  for (double t : {ts + 1.0, ts + 10.0, 0.5 * (ts + t_end), t_end}) {
    const long double bound = amp * std::exp(-a * (t - ts)) + 4 * kSdofEps * xc;
    EXPECT_LE(std::abs(ref.x(t) - xc), bound) << "t = " << t;
  }
}

// the report: first switch times of the seed's case from rest. onsets and releases
// alternate, starting with an onset.
TEST(SdofReference, PrintsTheFirstSwitchTimesOfThePaperCase) {
  const SdofReference ref(Paper(true), 10.0);
  ASSERT_GE(ref.switch_times().size(), 5u);
  std::cout << "  seed §6.1, with contact, from rest: " << ref.switch_times().size()
            << " switches in 10 s; the first ones:\n";
  const auto& ph = ref.phases();
  for (std::size_t i = 0; i < std::min<std::size_t>(8, ref.switch_times().size()); ++i) {
    const SdofReference::Phase& next = ph[i + 1];
    EXPECT_EQ(next.contact, i % 2 == 0);
    std::cout << "    " << (next.contact ? "onset   " : "release ") << std::setprecision(17)
              << ref.switch_times()[i] << " s, v = " << std::setprecision(9) << next.v_start_m_s
              << " m/s\n";
  }
  std::cout << std::setprecision(6);
}

}  // namespace
}  // namespace rq
