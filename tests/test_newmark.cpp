// tests of solvers/newmark: closed forms, observed order, the three forms against each
// other, the gap-spring problem of seed §6.1 against its piecewise exact solution, bad
// options, step failure, no allocation per step, and the round-off study of §6.1.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/force_terms.h"
#include "core/second_order_system.h"
#include "core/types.h"
#include "solvers/newmark.h"

#include "studies/cli/allocation_counter.h"  // g_count_allocations, g_allocations

namespace rq {
namespace {

constexpr double kNewmarkEps = std::numeric_limits<double>::epsilon();
const NewmarkForm kForms[] = {NewmarkForm::kTotal, NewmarkForm::kIncremental,
                              NewmarkForm::kAcceleration};

// f_i += amplitude sin(omega t).
class SineForce final : public ForceTerm {
 public:
  SineForce(int dof, double amplitude_N, double omega_rad_s)
      : dof_(dof), f0_(amplitude_N), w_(omega_rad_s) {}
  std::string Name() const override { return "sine"; }
  void AddForce(double t, const Vector&, const Vector&, Vector& f) const override {
    f[dof_] += f0_ * std::sin(w_ * t);
  }
  bool HasJacobian() const override { return true; }

 private:
  int dof_;
  double f0_, w_;
};

// f_i += -k3 q_i^3, with or without its Jacobian.
class CubicSpring final : public ForceTerm {
 public:
  CubicSpring(int dof, double k3_N_per_m3, bool with_jacobian)
      : dof_(dof), k3_(k3_N_per_m3), jac_(with_jacobian) {}
  std::string Name() const override { return "cubic"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    f[dof_] -= k3_ * q[dof_] * q[dof_] * q[dof_];
  }
  bool HasJacobian() const override { return jac_; }
  void AddJacobian(double, const Vector& q, const Vector&, Triplets& dfdq,
                   Triplets&) const override {
    dfdq.emplace_back(dof_, dof_, -3.0 * k3_ * q[dof_] * q[dof_]);
  }

 private:
  int dof_;
  double k3_;
  bool jac_;
};

Vector Vec1(double x) { return Vector::Constant(1, x); }
Vector Vec2(double x, double y) {
  Vector v(2);
  v << x, y;
  return v;
}

// q (n_dof) at every grid point 0..steps.
std::vector<Vector> Integrate(const SecondOrderSystem& sys, const NewmarkOptions& o, double h,
                              int64_t steps, const Vector& q0, const Vector& v0,
                              IntegratorStats* stats = nullptr) {
  State s = MakeState(sys.size(), 0.0, h);
  s.q = q0;
  s.v = v0;
  Newmark nm(o);
  nm.Initialize(sys, s);
  std::vector<Vector> out;
  out.reserve(static_cast<size_t>(steps) + 1);
  out.push_back(s.q);
  for (int64_t n = 1; n <= steps; ++n) {
    nm.AdvanceTo(s, n);
    out.push_back(s.q);
  }
  if (stats) *stats = nm.stats();
  return out;
}

NewmarkOptions WithForm(NewmarkOptions o, NewmarkForm form) {
  o.form = form;
  return o;
}

// the seed §6.1 problem (Fig. 6): unit mass, omega = 2 pi / 10 rad/s, zeta = 0.1,
// gravity 9.8 N, optionally a contact spring 5e3 N/m beyond a gap of 0.03 m.
constexpr double kGapOmega = 2.0 * kPi / 10.0;
constexpr double kGapZeta = 0.1;
constexpr double kGapG = 9.8;
constexpr double kGapK = 5e3;
constexpr double kGapG0 = 0.03;

SecondOrderSystem SeedProblem(bool contact) {
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(Vec1(kGapOmega), Vec1(kGapZeta));
  sys.AddForceTerm(std::make_shared<ConstantForce>(Vec1(kGapG)));
  if (contact) sys.AddForceTerm(std::make_shared<GapSpring>(0, kGapK, kGapG0));
  return sys;
}

// the exact solution of x'' + c x' + w2 x = g - k (x - G)_+, x(0) = x0, v(0) = v0, built
// from linear phases: in each, x'' + c x' + p x = r has constant coefficients and a
// closed form; a phase ends where x - G changes sign, bracketed on a 1e-5 s scan
// (contact lasts ~0.044 s, a flight ~0.16 s) and refined by bisection. long double:
// the free phase oscillates about g/w^2 = 24.8 m, so double would floor at ~5e-15 m.
class PiecewiseExact {
 public:
  using Real = long double;
  PiecewiseExact(Real w2, Real c, Real g, Real k, Real gap, Real x0, Real v0, Real t_end) : c_(c) {
    Phase ph{0.0L, x0, v0, 0.0L, 0.0L, x0 > gap};
    for (;;) {
      ph.p = ph.contact ? w2 + k : w2;
      ph.r = ph.contact ? g + k * gap : g;
      phases_.push_back(ph);
      const Real side = ph.contact ? 1.0L : -1.0L, dt = 1e-5L;
      Real ta = ph.t0, tb = ph.t0, x, v;
      bool found = false;
      while (tb < t_end) {
        ta = tb;
        tb = ta + dt;
        Eval(ph, tb, &x, &v);
        if ((x - gap) * side < 0.0L) {
          found = true;
          break;
        }
      }
      if (!found) break;
      for (int i = 0; i < 200; ++i) {
        const Real tm = 0.5L * (ta + tb);
        if (tm == ta || tm == tb) break;
        Eval(ph, tm, &x, &v);
        ((x - gap) * side < 0.0L ? tb : ta) = tm;
      }
      Eval(ph, tb, &x, &v);
      switches_.push_back(static_cast<double>(tb));
      ph = Phase{tb, gap, v, 0.0L, 0.0L, !ph.contact};
    }
  }
  Real X(Real t) const {
    size_t i = phases_.size() - 1;
    while (i > 0 && phases_[i].t0 > t) --i;
    Real x, v;
    Eval(phases_[i], t, &x, &v);
    return x;
  }
  const std::vector<double>& switches() const { return switches_; }

 private:
  struct Phase {
    Real t0, x0, v0, p, r;
    bool contact;
  };
  void Eval(const Phase& ph, Real t, Real* x, Real* v) const {
    const Real s = 0.5L * c_, wd = std::sqrt(ph.p - s * s), xe = ph.r / ph.p;
    const Real tau = t - ph.t0, y0 = ph.x0 - xe, b = (ph.v0 + s * y0) / wd;
    const Real e = std::exp(-s * tau), co = std::cos(wd * tau), si = std::sin(wd * tau);
    *x = xe + e * (y0 * co + b * si);
    *v = e * ((b * wd - s * y0) * co - (y0 * wd + s * b) * si);
  }
  Real c_;
  std::vector<Phase> phases_;
  std::vector<double> switches_;
};

PiecewiseExact SeedExactWithContact(double t_end) {
  return PiecewiseExact(kGapOmega * kGapOmega, 2.0 * kGapZeta * kGapOmega, kGapG, kGapK, kGapG0,
                        0.0, 0.0, t_end);
}

// ---------------------------------------------------------------- (1) closed forms

// undamped free vibration, q(0) = 1, v(0) = 0. the average-acceleration method is the
// trapezoidal rule on (q, v), whose step is the Cayley transform of [[0,1],[-w^2,0]]:
// eigenvalues exp(+-i theta), theta = 2 atan(omega h / 2), with the eigenvectors of the
// exact flow, so q_n = cos(n theta) and q^2 + (v/omega)^2 = 1 exactly. hence no
// amplitude decay and T_bar/T = omega h / theta (Chopra, Dynamics of Structures, §5.5).
TEST(Newmark, AverageAccelerationFreeVibrationIsItsDiscreteClosedForm) {
  const double omega = 2.0 * kPi, h = 0.05;  // T = 1 s, h/T = 0.05
  const int steps = 400;                     // 20 periods
  const double theta = 2.0 * std::atan(0.5 * omega * h);
  const SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(Vec1(omega), Vec1(0.0));
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    State s = MakeState(1, 0.0, h);
    s.q << 1.0;
    Newmark nm(WithForm(NewmarkOptions::AverageAcceleration(), form));
    nm.Initialize(sys, s);
    // round-off: the worst form (total) puts eps |q| a0 into a, i.e. a relative error
    // of ~ 2 eps / (omega h) ~ 6 eps per step in v / omega; 400 steps accumulate at most
    // ~ 3e-13. tolerance 1e-11.
    const double tol = 1e-11;
    double max_err = 0.0, max_amp_err = 0.0, first_up = -1.0, last_up = -1.0;
    int crossings = 0;
    double q_prev = s.q[0];
    for (int n = 1; n <= steps; ++n) {
      nm.Step(s);
      max_err = std::max(max_err, std::abs(s.q[0] - std::cos(n * theta)));
      max_amp_err = std::max(max_amp_err, std::abs(std::hypot(s.q[0], s.v[0] / omega) - 1.0));
      if (q_prev < 0.0 && s.q[0] >= 0.0) {  // upward zero crossing, secant root
        const double tc = s.TimeAt(n - 1) + h * (-q_prev) / (s.q[0] - q_prev);
        if (first_up < 0.0) first_up = tc;
        last_up = tc;
        ++crossings;
      }
      q_prev = s.q[0];
    }
    EXPECT_LT(max_err, tol);
    EXPECT_LT(max_amp_err, tol);
    // period from the mean spacing of upward crossings. a secant root of samples of
    // sin spaced theta apart errs by at most max_a a (theta - a)(theta - 2a)/6
    // ~ 0.016 theta^3 = 5e-4 rad; two such errors over 19 periods (38 pi rad) give
    // < 1e-5 relative. Chopra's elongation here is omega h / theta - 1 = 8.2e-3, 80
    // times the tolerance 1e-4, so the check tells the elongated period from T.
    ASSERT_GE(crossings, 20);
    const double t_bar = (last_up - first_up) / (crossings - 1);
    const double expected = omega * h / theta;  // T_bar / T
    EXPECT_NEAR(t_bar / (2.0 * kPi / omega), expected, 1e-4);
  }
}

// ---------------------------------------------------------------- (2) observed order

// x'' + 2 zeta w x' + w^2 x = F0 sin(W t), x(0) = x0, v(0) = v0: particular
// C sin Wt + D cos Wt with (w^2 - W^2) C - 2 zeta w W D = F0, (w^2 - W^2) D + 2 zeta w W C
// = 0, plus exp(-zeta w t)(A cos wd t + B sin wd t) matching the initial state.
struct ForcedSdof {
  double w = 2.0 * kPi, zeta = 0.05, f0 = 1.0, wf = 3.0, x0 = 0.01, v0 = 0.2;
  double X(double t) const {
    const double d2 = w * w - wf * wf, cw = 2.0 * zeta * w * wf, den = d2 * d2 + cw * cw;
    const double c = f0 * d2 / den, d = -f0 * cw / den;
    const double wd = w * std::sqrt(1.0 - zeta * zeta), s = zeta * w;
    const double a = x0 - d, b = (v0 + s * a - c * wf) / wd;
    return std::exp(-s * t) * (a * std::cos(wd * t) + b * std::sin(wd * t)) + c * std::sin(wf * t) +
           d * std::cos(wf * t);
  }
};

double MaxErrorForced(const NewmarkOptions& o, double h) {
  const ForcedSdof p;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(Vec1(p.w), Vec1(p.zeta));
  sys.AddForceTerm(std::make_shared<SineForce>(0, p.f0, p.wf));
  const int64_t steps = std::llround(2.0 / h);  // 2 s
  const auto q = Integrate(sys, o, h, steps, Vec1(p.x0), Vec1(p.v0));
  double e = 0.0;
  for (int64_t n = 0; n <= steps; ++n)
    e = std::max(e, std::abs(q[static_cast<size_t>(n)][0] - p.X(static_cast<double>(n) * h)));
  return e;
}

// the scheme is second order for gamma = 1/2 (and HHT with its gamma, beta). at
// omega h <= 0.063 the next term of the error is (omega h)^2 ~ 4e-3 relative, far
// inside the 0.1 allowed on the rate; errors (~1e-6 .. 1e-8) are far above round-off.
TEST(Newmark, ObservedOrderIsTwoOnAForcedDampedOscillator) {
  const struct {
    const char* name;
    NewmarkOptions o;
  } schemes[] = {{"average", NewmarkOptions::AverageAcceleration()},
                 {"linear", NewmarkOptions::LinearAcceleration()},
                 {"hht-0.1", NewmarkOptions::HHT(-0.1)}};
  for (const auto& sc : schemes) {
    for (NewmarkForm form : kForms) {
      SCOPED_TRACE(std::string(sc.name) + " " + ToString(form));
      double h = 0.01, e_prev = MaxErrorForced(WithForm(sc.o, form), h);
      for (int k = 0; k < 3; ++k) {
        h *= 0.5;
        const double e = MaxErrorForced(WithForm(sc.o, form), h);
        EXPECT_NEAR(std::log2(e_prev / e), 2.0, 0.1) << "h = " << h;
        e_prev = e;
      }
    }
  }
}

// HHT damps the high modes: as omega h -> infinity its principal roots meet at the
// spectral radius (1+alpha)/(1-alpha) (Hilber, Hughes & Taylor 1977), so
// |q_n| <~ C (1 + n) rho^n (a double root); the average-acceleration method
// keeps |q|^2 + |v/omega|^2 = 1 at any omega h.
TEST(Newmark, HhtDampsHighFrequenciesAndAverageAccelerationDoesNot) {
  const double omega = 1.0, h = 1e4;  // omega h = 1e4
  const SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(Vec1(omega), Vec1(0.0));
  const double alpha = -0.1, rho = (1.0 + alpha) / (1.0 - alpha);
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    const auto hht =
        Integrate(sys, WithForm(NewmarkOptions::HHT(alpha), form), h, 200, Vec1(1.0), Vec1(0.0));
    // envelope with C = 100: a double root gives |q_n| ~ |A + B n| rho^n with A, B of
    // order the initial state (1); 100 leaves room for the eigenvector conditioning.
    for (int n = 10; n <= 200; ++n)
      EXPECT_LE(std::abs(hht[n][0]), 100.0 * (1.0 + n) * std::pow(rho, n)) << "n = " << n;
    State s = MakeState(1, 0.0, h);
    s.q << 1.0;
    Newmark avg(WithForm(NewmarkOptions::AverageAcceleration(), form));
    avg.Initialize(sys, s);
    avg.AdvanceTo(s, 200);
    // round-off at large omega h: the acceleration form forms q = q~ + beta h^2 a with
    // |q~| ~ (omega h)^2/4 |q|, losing eps (omega h)^2/4 ~ 6e-9 of |q| per step; 200
    // steps accumulate at most 200 eps (omega h)^2 / 4 = 1.1e-6. tolerance 4x that.
    EXPECT_NEAR(std::hypot(s.q[0], s.v[0] / omega), 1.0, 200.0 * kNewmarkEps * 1e8);
  }
}

// ---------------------------------------------------------------- (3) forms agree

// a 2-dof system with a full mass matrix, Rayleigh damping, a constant and a harmonic
// load. the forms differ only in round-off. the total form is the worst: it rounds q
// at eps |q| and turns that into a0 eps |q| of acceleration, i.e. (gamma/(beta h)) eps |q|
// = 2e3 eps |q| of velocity per step (h = 1e-3); over t = 2 s that moves q by at most
// ~ 2 * 2e3 eps |q| = 1e-12 |q|. tolerance 1e-10 max|q|.
TEST(Newmark, TheThreeFormsAgreeOnAGeneralMdofSystem) {
  SparseMatrix m(2, 2), k(2, 2);
  m.insert(0, 0) = 2.0;
  m.insert(0, 1) = 0.3;
  m.insert(1, 0) = 0.3;
  m.insert(1, 1) = 1.0;
  k.insert(0, 0) = 600.0;
  k.insert(0, 1) = -200.0;
  k.insert(1, 0) = -200.0;
  k.insert(1, 1) = 200.0;
  SparseMatrix c = 0.1 * m + 1e-3 * k;
  SecondOrderSystem sys(m, c, k);
  sys.AddForceTerm(std::make_shared<ConstantForce>(Vec2(9.8, 4.9)));
  sys.AddForceTerm(std::make_shared<SineForce>(1, 50.0, 7.0));
  const double h = 1e-3;
  const int64_t steps = 2000;
  for (double alpha : {0.0, -0.1}) {
    const NewmarkOptions base =
        alpha == 0.0 ? NewmarkOptions::AverageAcceleration() : NewmarkOptions::HHT(alpha);
    const auto ref = Integrate(sys, WithForm(base, NewmarkForm::kTotal), h, steps,
                               Vec2(0.01, -0.02), Vec2(0.0, 0.1));
    double qmax = 0.0;
    for (const Vector& q : ref) qmax = std::max(qmax, q.lpNorm<Eigen::Infinity>());
    for (NewmarkForm form : {NewmarkForm::kIncremental, NewmarkForm::kAcceleration}) {
      SCOPED_TRACE(ToString(form) + " alpha " + std::to_string(alpha));
      const auto q =
          Integrate(sys, WithForm(base, form), h, steps, Vec2(0.01, -0.02), Vec2(0.0, 0.1));
      double d = 0.0;
      for (size_t n = 0; n < q.size(); ++n)
        d = std::max(d, (q[n] - ref[n]).lpNorm<Eigen::Infinity>());
      EXPECT_LT(d, 1e-10 * qmax);
    }
  }
}

// the same on the nonlinear seed problem (contact, Newton) with and without HHT, at
// h = 1e-4 over 1 s. the total form's round-off, (gamma/(beta h)) eps max|q| of
// velocity per step (2e4 * 2.2e-16 * 0.043 m = 1.9e-13 m/s), moves x by at most that
// times N = 1e4 steps times T = 1 s, doubled for the reflections at later impacts:
// 3.8e-9 m. the step residuals add gamma T^2 r_max (and N r_max / k_min for the
// incremental form, whose out-of-balance is never corrected; k_min = w^2 = 0.39 N/m).
TEST(Newmark, TheThreeFormsAgreeOnTheContactProblem) {
  const SecondOrderSystem sys = SeedProblem(true);
  const double h = 1e-4, t_end = 1.0;
  const int64_t steps = 10000;
  for (double alpha : {0.0, -0.1}) {
    const NewmarkOptions base =
        alpha == 0.0 ? NewmarkOptions::AverageAcceleration() : NewmarkOptions::HHT(alpha);
    IntegratorStats s_ref;
    const auto ref =
        Integrate(sys, WithForm(base, NewmarkForm::kTotal), h, steps, Vec1(0.0), Vec1(0.0), &s_ref);
    for (NewmarkForm form : {NewmarkForm::kIncremental, NewmarkForm::kAcceleration}) {
      SCOPED_TRACE(ToString(form) + " alpha " + std::to_string(alpha));
      IntegratorStats st;
      const auto q = Integrate(sys, WithForm(base, form), h, steps, Vec1(0.0), Vec1(0.0), &st);
      double d = 0.0;
      for (size_t n = 0; n < q.size(); ++n) d = std::max(d, std::abs(q[n][0] - ref[n][0]));
      const double r = s_ref.max_residual + st.max_residual;
      double bound = 2.0 * steps * (base.gamma / (base.beta * h)) * kNewmarkEps * 0.043 * t_end +
                     base.gamma * t_end * t_end * r;
      if (form == NewmarkForm::kIncremental) bound += 2.0 * steps * r / (kGapOmega * kGapOmega);
      EXPECT_LT(d, bound);
      std::printf(
          "[ forms    ] contact alpha %5.2f %-12s max|q - q_total| = %.3e m "
          "(bound %.1e, max residual %.1e N)\n",
          alpha, ToString(form).c_str(), d, bound, st.max_residual);
    }
  }
}

// the scalar path (n_dof = 1) and the sparse path are the same algorithm: the seed
// problem alone and as dof 0 of a decoupled 2-dof system agree to round-off (the sparse
// LDLT of a diagonal matrix divides by the same pivot).
TEST(Newmark, ScalarAndSparsePathsAgree) {
  const SecondOrderSystem one = SeedProblem(true);
  SecondOrderSystem two =
      SecondOrderSystem::ModalDiagonal(Vec2(kGapOmega, 3.0), Vec2(kGapZeta, 0.02));
  two.AddForceTerm(std::make_shared<ConstantForce>(Vec2(kGapG, 1.0)));
  two.AddForceTerm(std::make_shared<GapSpring>(0, kGapK, kGapG0));
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    const NewmarkOptions o = WithForm(NewmarkOptions::HHT(-0.05), form);
    const auto a = Integrate(one, o, 1e-4, 5000, Vec1(0.0), Vec1(0.0));
    const auto b = Integrate(two, o, 1e-4, 5000, Vec2(0.0, 0.0), Vec2(0.0, 0.0));
    double d = 0.0;
    for (size_t n = 0; n < a.size(); ++n) d = std::max(d, std::abs(a[n][0] - b[n][0]));
    EXPECT_LT(d, 1e-12);  // |q| ~ 0.04 m; a few ulp per step over 5000 steps
  }
}

// ---------------------------------------------------------------- (4) gap spring

// seed §6.1 with contact, h = 1e-4 (and h/2, h/4) over 1 s, Newton. the exact
// solution is piecewise closed form (PiecewiseExact): the mass falls 0.03 m under
// gravity, hits the 5e3 N/m spring at 0.078 s and bounces about 6 times.
TEST(Newmark, GapSpringMatchesThePiecewiseExactSolution) {
  const SecondOrderSystem sys = SeedProblem(true);
  const double c = 2.0 * kGapZeta * kGapOmega;  // 0.126 1/s
  const PiecewiseExact ref = SeedExactWithContact(1.0);
  // check of the reference: free fall x = g t^2/2 (1 - c t/3 + ..) reaches G at
  // t = sqrt(2 G/g) (1 + c t/6) = 0.078374 s; the next terms (c t)^2 and
  // w^2 t^2 are ~1e-4 relative.
  ASSERT_GE(ref.switches().size(), 8u);
  const double t_ff = std::sqrt(2.0 * kGapG0 / kGapG);
  EXPECT_NEAR(ref.switches()[0], t_ff * (1.0 + c * t_ff / 6.0), 3e-4 * t_ff);
  // a priori error bound. the force is C0 with a jump [da/dt] = k |v| in its slope at
  // each of the N_k contact switches; the trapezoid rule on such a step errs in v by
  // [da/dt] h^2 theta (1 - theta)/2 <= k |v| h^2 / 8 (theta: where the switch falls in
  // the step), |v| <= sqrt(2 g G) (energy does not grow from E(0) = 0). a velocity error
  // moves x by at most ~ its value times the remaining time T = 1 s; factor 2 for the
  // reflection at later impacts. the smooth part adds the phase error
  // w_c T (w_c h)^2 / 12 on an amplitude <= 0.013 m, w_c = sqrt(k): 383 h^2 m.
  // so e(h) <= (2 N_k k sqrt(2 g G) T / 8 + 400) h^2. the kink term's coefficient
  // theta (1 - theta) changes with h, so the ratio e(h)/e(h/2) is not asserted.
  const double v_max = std::sqrt(2.0 * kGapG * kGapG0);
  const double c_bound =
      2.0 * static_cast<double>(ref.switches().size()) * kGapK * v_max * 1.0 / 8.0 + 400.0;
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    for (double h : {1e-4, 5e-5, 2.5e-5}) {
      IntegratorStats st;
      const int64_t steps = std::llround(1.0 / h);
      const auto q = Integrate(sys, WithForm(NewmarkOptions::AverageAcceleration(), form), h, steps,
                               Vec1(0.0), Vec1(0.0), &st);
      double err = 0.0, qmin = 1e9, qmax = -1e9;
      for (int64_t n = 0; n <= steps; ++n) {
        const double x = q[static_cast<size_t>(n)][0];
        err = std::max(err,
                       static_cast<double>(std::abs(x - ref.X(n * static_cast<long double>(h)))));
        qmin = std::min(qmin, x);
        qmax = std::max(qmax, x);
      }
      EXPECT_LT(err, c_bound * h * h) << "h = " << h;
      // the piecewise-linear force makes Newton exact once the contact state of the
      // iterate is right: one solve, plus one when the predictor is on the wrong side.
      EXPECT_EQ(st.steps, steps);
      EXPECT_GE(st.iterations, steps);
      EXPECT_LE(st.max_iterations_in_step, 3);
      EXPECT_LT(st.iterations, steps + steps / 100);
      // bounded: the energy E = v^2/2 + w^2 q^2/2 + k (q - G)_+^2/2 - g q of the exact
      // solution does not grow from E(0) = 0, so q >= 0 (every term is >= 0 for q < 0)
      // and the penetration p obeys k p^2/2 <= g (G + p): p <= 0.0130 m. the scheme may
      // exceed these by its error bound.
      EXPECT_GE(qmin, -c_bound * h * h);
      EXPECT_LE(qmax, kGapG0 + 0.0130 + c_bound * h * h);
      std::printf(
          "[ gap      ] %-12s h = %.1e  max|q - exact| = %.3e m (bound %.1e)"
          "  iterations %lld\n",
          ToString(form).c_str(), h, err, c_bound * h * h, static_cast<long long>(st.iterations));
    }
  }
}

// Newton (with the Jacobian) and modified Newton (without) solve the same step
// equation to the same tolerance, so they agree to that tolerance, and Newton needs
// fewer iterations. a hardening cubic spring: x'' + x + 1e4 x^3 = 0, x(0) = 0.1.
TEST(Newmark, NewtonAndModifiedNewtonAgreeOnACubicSpring) {
  auto make = [](bool jac) {
    SecondOrderSystem s = SecondOrderSystem::ModalDiagonal(Vec1(1.0), Vec1(0.0));
    s.AddForceTerm(std::make_shared<CubicSpring>(0, 1e4, jac));
    return s;
  };
  const SecondOrderSystem with = make(true), without = make(false);
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    const NewmarkOptions o = WithForm(NewmarkOptions::AverageAcceleration(), form);
    IntegratorStats sn, sm;
    const auto a = Integrate(with, o, 1e-3, 2000, Vec1(0.1), Vec1(0.0), &sn);
    const auto b = Integrate(without, o, 1e-3, 2000, Vec1(0.1), Vec1(0.0), &sm);
    double d = 0.0;
    for (size_t n = 0; n < a.size(); ++n) d = std::max(d, std::abs(a[n][0] - b[n][0]));
    // a step that stops with out-of-balance r solves the scheme with an extra force r
    // at that step: an impulse gamma h r / M, which moves x by at most that times the
    // run time T. over N steps: N gamma h r_max T / M = gamma T^2 r_max / M. the
    // incremental form never corrects r (Chopra's form assumes equilibrium at t_n), so
    // there the errors add up to a static load <= N r_max on a stiffness >= K = 1 N/m,
    // displacing by <= 2 N r_max / K (dynamic factor 2).
    const double r = sn.max_residual + sm.max_residual, t_end = 2.0, n_steps = 2000.0;
    double bound = 0.5 * t_end * t_end * r;
    if (form == NewmarkForm::kIncremental) bound += 2.0 * n_steps * r / 1.0;
    EXPECT_LE(d, bound) << "max residuals " << sn.max_residual << ", " << sm.max_residual;
    EXPECT_GT(sn.jacobian_evals, 0);
    EXPECT_EQ(sm.jacobian_evals, 0);
    EXPECT_LT(sn.iterations, sm.iterations);
    EXPECT_LE(sn.max_iterations_in_step, 4);  // quadratic from an O(h^3) predictor
    EXPECT_LE(sn.max_residual, 1e-12 + 1e-12 * 1e4 * 1e-3);
  }
}

// ---------------------------------------------------------------- (5) bad input

void ExpectInputError(const NewmarkOptions& o, const std::string& option,
                      const std::string& value) {
  try {
    Newmark nm(o);
    ADD_FAILURE() << "no InputError for " << option;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'" + option + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
  }
}

TEST(Newmark, BadOptionsThrowInputErrorNamingTheOption) {
  NewmarkOptions o;
  o.beta = 0.0;
  ExpectInputError(o, "beta", "= 0");
  o.beta = -0.25;
  ExpectInputError(o, "beta", "-0.25");
  o.beta = std::nan("");
  ExpectInputError(o, "beta", "nan");
  o = NewmarkOptions();
  o.gamma = -0.5;
  ExpectInputError(o, "gamma", "-0.5");
  o = NewmarkOptions();
  o.alpha = 0.1;
  ExpectInputError(o, "alpha", "0.1");
  ExpectInputError(NewmarkOptions::HHT(-0.5), "alpha", "-0.5");
  o = NewmarkOptions();
  o.max_iterations = 0;
  ExpectInputError(o, "max_iterations", "= 0");
  o = NewmarkOptions();
  o.force_rtol = -1.0;
  ExpectInputError(o, "force_rtol", "-1");
  o = NewmarkOptions();
  o.force_atol = -1.0;
  ExpectInputError(o, "force_atol", "-1");
  // gamma < 1/2 amplifies but is allowed; the presets are valid
  o = NewmarkOptions();
  o.gamma = 0.4;
  EXPECT_NO_THROW(Newmark{o});
  EXPECT_NO_THROW(Newmark{NewmarkOptions::HHT(-1.0 / 3.0)});
  EXPECT_NO_THROW(Newmark{NewmarkOptions::LinearAcceleration()});

  // h <= 0 is the user's
  const SecondOrderSystem sys = SeedProblem(false);
  State s = MakeState(1, 0.0, 0.0);
  Newmark nm;
  try {
    nm.Initialize(sys, s);
    ADD_FAILURE() << "no InputError for h = 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("state.h"), std::string::npos) << e.what();
  }
}

TEST(Newmark, FormNamesRoundTripAndUnknownNamesThrow) {
  for (NewmarkForm form : kForms) EXPECT_EQ(NewmarkFormFromString(ToString(form)), form);
  EXPECT_EQ(ToString(NewmarkForm::kTotal), "total");
  EXPECT_EQ(ToString(NewmarkForm::kIncremental), "incremental");
  EXPECT_EQ(ToString(NewmarkForm::kAcceleration), "acceleration");
  try {
    NewmarkFormFromString("Total");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'Total'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("total, incremental, acceleration"), std::string::npos) << msg;
  }
  EXPECT_EQ(Newmark().Name(), "newmark");
}

// ---------------------------------------------------------------- (6) step failure

// one Newton iteration on a strongly nonlinear step cannot meet 1e-12: the cubic
// spring 1e8 q^3 at q = 0.1 gives 1e5 N, and the predictor misses q_{n+1} by O(h^3).
TEST(Newmark, StepFailureLeavesTheStateAtTheStartOfTheStep) {
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(Vec1(1.0), Vec1(0.0));
  sys.AddForceTerm(std::make_shared<CubicSpring>(0, 1e8, true));
  for (NewmarkForm form : kForms) {
    SCOPED_TRACE(ToString(form));
    NewmarkOptions o = WithForm(NewmarkOptions::AverageAcceleration(), form);
    o.max_iterations = 1;
    State s = MakeState(1, 0.0, 1e-4);
    s.q << 0.1;
    Newmark nm(o);
    nm.Initialize(sys, s);
    const State before = s;
    try {
      nm.AdvanceTo(s, 10);
      ADD_FAILURE() << "no StepFailure";
    } catch (const StepFailure& e) {
      EXPECT_EQ(e.step(), 1);
      EXPECT_DOUBLE_EQ(e.time(), 1e-4);
      EXPECT_NE(std::string(e.what()).find("out-of-balance force"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.n, before.n);
    EXPECT_EQ(s.q[0], before.q[0]);
    EXPECT_EQ(s.v[0], before.v[0]);
    EXPECT_EQ(s.a[0], before.a[0]);
    // with the default iteration budget the same step converges
    Newmark ok(WithForm(NewmarkOptions::AverageAcceleration(), form));
    State s2 = before;
    ok.Initialize(sys, s2);
    EXPECT_NO_THROW(ok.AdvanceTo(s2, 10));
    EXPECT_GT(ok.stats().max_iterations_in_step, 1);
  }
}

// ---------------------------------------------------------------- performance

#ifdef RQ_COUNT_ALLOCATIONS
// no heap allocation per step once the workspace exists: n = 1 (scalar path) with
// contact switching on and off, and n = 2 (sparse path, LDLT) with a constant Jacobian.
TEST(Newmark, StepsDoNotAllocate) {
  {
    std::vector<int>* probe = nullptr;
    g_count_allocations = true;
    probe = new std::vector<int>(100);
    g_count_allocations = false;
    delete probe;
    if (g_allocations.load() == 0) GTEST_SKIP() << "malloc is not interposed";
    g_allocations = 0;
  }
  const SecondOrderSystem one = SeedProblem(true);
  SecondOrderSystem two =
      SecondOrderSystem::ModalDiagonal(Vec2(kGapOmega, 3.0), Vec2(kGapZeta, 0.02));
  two.AddForceTerm(std::make_shared<ConstantForce>(Vec2(kGapG, 1.0)));
  two.AddForceTerm(std::make_shared<GapSpring>(1, kGapK, kGapG0));
  const SecondOrderSystem* systems[] = {&one, &two};
  for (const SecondOrderSystem* sys : systems) {
    for (NewmarkForm form : kForms) {
      SCOPED_TRACE(ToString(form) + " n = " + std::to_string(sys->size()));
      State s = MakeState(sys->size(), 0.0, 1e-4);
      Newmark nm(WithForm(NewmarkOptions::HHT(-0.05), form));
      nm.Initialize(*sys, s);
      // warm-up to 1 s: the first contacts (0.078 s for n = 1; 0.25 s for dof 1 of n = 2)
      // have made the one Newton factorisation the constant contact Jacobian needs
      nm.AdvanceTo(s, 10000);
      g_allocations = 0;
      g_count_allocations = true;
      nm.AdvanceTo(s, 30000);  // 2 s more: several contact openings and closings
      g_count_allocations = false;
      EXPECT_EQ(g_allocations.load(), 0);
    }
  }
}
#endif

// timing is reported, not asserted (STYLE.md: timing belongs to benchmarks). the best
// of 10 chunks of 1e5 steps (h = 1e-5 s, 10 s in all: ~50 bounces with contact), as
// other work on a shared machine only ever adds time.
TEST(Newmark, ReportNanosecondsPerStep) {
  const SecondOrderSystem contact = SeedProblem(true);
  const SecondOrderSystem linear = SeedProblem(false);
  for (const SecondOrderSystem* sys : {&contact, &linear}) {
    for (NewmarkForm form : kForms) {
      State s = MakeState(1, 0.0, 1e-5);
      Newmark nm(WithForm(NewmarkOptions::AverageAcceleration(), form));
      nm.Initialize(*sys, s);
      const int64_t chunk = 100000;
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 10; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        nm.AdvanceTo(s, s.n + chunk);
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / chunk);
      }
      std::printf("[ timing   ] 1 dof %-10s %-12s %6.1f ns/step  (%.3f iterations/step)\n",
                  sys == &contact ? "contact" : "no contact", ToString(form).c_str(), best,
                  static_cast<double>(nm.stats().iterations) / static_cast<double>(s.n));
      EXPECT_EQ(s.n, 10 * chunk);
    }
  }
}

// ---------------------------------------------------------------- round-off, seed §6.1

// x'' + 2 zeta w x' + w^2 x = g, x(0) = v(0) = 0:
//   x = x_s (1 - exp(-zeta w t)(cos wd t + zeta/sqrt(1 - zeta^2) sin wd t)),
//   x_s = g / w^2, evaluated in long double (1 - exp(..) cancels at small t).
long double SeedExact(long double t) {
  const long double w = 2.0L * 3.14159265358979323846264338327950288L / 10.0L;
  const long double z = 0.1L, xs = 9.8L / (w * w), wd = w * std::sqrt(1.0L - z * z);
  return xs * (1.0L - std::exp(-z * w * t) *
                          (std::cos(wd * t) + z / std::sqrt(1.0L - z * z) * std::sin(wd * t)));
}

// the paper reports that Newmark "failed due to the round-off error" at h = 1e-6 and
// 1e-8. print max |x - x_exact| over 1e5 steps per form. the truncation error is
// ~ t (w h)^2/12 x relative, < 1e-15 m here, so what is printed is round-off.
TEST(Newmark, SeedRoundOffStudyPerForm) {
  const SecondOrderSystem sys = SeedProblem(false);
  const int64_t steps = 100000;
  for (double h : {1e-6, 1e-8}) {
    for (NewmarkForm form : kForms) {
      State s = MakeState(1, 0.0, h);
      Newmark nm(WithForm(NewmarkOptions::AverageAcceleration(), form));
      nm.Initialize(sys, s);
      double err = 0.0, xmax = 0.0, vmax = 0.0;
      for (int64_t n = 1; n <= steps; ++n) {
        nm.Step(s);
        const long double x = SeedExact(static_cast<long double>(n) * h);
        err = std::max(err, static_cast<double>(std::abs(s.q[0] - x)));
        xmax = std::max(xmax, static_cast<double>(std::abs(x)));
        vmax = std::max(vmax, std::abs(s.v[0]));
      }
      std::printf(
          "[ round-off] h = %.0e  %-12s %lld steps  max|x - exact| = %.3e m"
          "  (max|x| = %.3e m, relative %.2e)\n",
          h, ToString(form).c_str(), static_cast<long long>(steps), err, xmax, err / xmax);
      if (form == NewmarkForm::kAcceleration) {
        // the acceleration form solves (M + gamma h C + beta h^2 K) a = ... with a matrix
        // ~ M, so a carries relative round-off ~ eps; q and v pick up eps |q|, eps |v|
        // per step. linear accumulation over N steps, including v errors carried into q
        // over the run time T: N eps (max|x| + T max|v|). allow 10x that.
        const double t_end = steps * h;
        EXPECT_LT(err, 10.0 * steps * kNewmarkEps * (xmax + t_end * vmax));
      }
    }
  }
}

}  // namespace
}  // namespace rq

namespace rq {
namespace {

// the same study over longer runs, with and without contact (seed Fig. 7 runs for
// seconds): h = 1e-6 for 1e6 steps (1 s) and h = 1e-8 for 1e7 steps (0.1 s). the
// reference is sampled every 10th step. ~20 s; run with
//   test_newmark --gtest_also_run_disabled_tests --gtest_filter=*LongRuns*
TEST(Newmark, DISABLED_SeedRoundOffLongRuns) {
  const struct {
    double h;
    int64_t steps;
  } runs[] = {{1e-6, 1000000}, {1e-8, 10000000}};
  for (bool contact : {false, true}) {
    const SecondOrderSystem sys = SeedProblem(contact);
    for (const auto& run : runs) {
      const PiecewiseExact ref = SeedExactWithContact(run.h * run.steps + 1e-3);
      for (NewmarkForm form : kForms) {
        State s = MakeState(1, 0.0, run.h);
        Newmark nm(WithForm(NewmarkOptions::AverageAcceleration(), form));
        nm.Initialize(sys, s);
        double err = 0.0, xmax = 0.0;
        for (int64_t n = 10; n <= run.steps; n += 10) {
          nm.AdvanceTo(s, n);
          const long double t = n * static_cast<long double>(run.h);
          const long double x = contact ? ref.X(t) : SeedExact(t);
          err = std::max(err, static_cast<double>(std::abs(s.q[0] - x)));
          xmax = std::max(xmax, static_cast<double>(std::abs(x)));
        }
        std::printf(
            "[ long     ] %-10s h = %.0e %9lld steps  %-12s max|x - exact| = %.3e m"
            "  (max|x| %.3e m, relative %.2e; iterations/step %.3f)\n",
            contact ? "contact" : "no contact", run.h, static_cast<long long>(run.steps),
            ToString(form).c_str(), err, xmax, err / xmax,
            static_cast<double>(nm.stats().iterations) / run.steps);
      }
    }
  }
}

}  // namespace
}  // namespace rq
