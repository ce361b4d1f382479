// tests/test_integrator_conformance.cpp: one suite of the Integrator contract
// (solvers/integrator.h) run over every method: the exact scheme with m = 0..3, Newmark
// in its three forms, plain and HHT-alpha, CVODE (BDF, Adams) and IDA.
//
// the problem: two damped modes driven by a force linear in time,
//
//   z_i'' + 2 zeta_i omega_i z_i' + omega_i^2 z_i = b0_i + b1_i t,                (1)
//
// whose solution is the particular z_p = A t + B (A = b1 / omega^2, B = (b0 - c A) /
// omega^2, c = 2 zeta omega) plus the free vibration of the difference (Chopra §2.2).
// what is checked for each method:
//   - AdvanceTo(n): state.n == n, t0 and h untouched, the state on the closed form of (1)
//     at t0 + n h within the method's error bound; calls in chunks and in one go agree
//     to the bit; a call with n == state.n changes nothing;
//   - a force that throws StepFailure, or turns non-finite, past some time: StepFailure,
//     the state left at the last grid point before it, bit for bit the state of a run
//     that stopped there; the run then continues from it;
//   - a state changed from outside (q, v jump between two calls): the next steps are
//     those of a fresh integrator started from the new state, and on the closed form
//     from the new initial conditions;
//   - history: one commit per accepted step, none for trials, the state's history the
//     committed one, the last commit at the returned grid point;
//   - stats: the counts each method must make (independent count of f by the term);
//   - no heap allocation per step after a warm-up (malloc counted in this binary).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/second_order_system.h"
#include "core/types.h"
#include "core/verify.h"
#include "solvers/exact_modal.h"
#include "solvers/newmark.h"
#include "solvers/sundials_cvode.h"
#include "solvers/sundials_ida.h"
#include "studies/io/integrator_config.h"
#include "studies/io/json_reader.h"

#include "studies/cli/allocation_counter.h"  // g_count_allocations, g_allocations

namespace rq {
namespace {

using LD = long double;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------- the problem (1)

constexpr int kDofs = 2;
constexpr double kOmega[kDofs] = {2.0 * kPi * 2.0, 2.0 * kPi * 5.0};  // rad/s
constexpr double kZeta[kDofs] = {0.05, 0.02};
constexpr double kB0[kDofs] = {3.0, -1.0};    // N (unit modal mass)
constexpr double kB1[kDofs] = {20.0, 40.0};   // N/s
constexpr double kQ0[kDofs] = {0.01, -0.02};  // m
constexpr double kV0[kDofs] = {0.3, 0.5};     // m/s
constexpr double kT0 = 0.1;                   // s, not 0: the grid is t0 + n h
constexpr double kH = 1e-3;                   // s; omega h <= 0.031

// mode i of (1) from (ts, zs, vs): z and z' at t (long double: the free part cancels).
struct ModeExact {
  LD omega, zeta, b0, b1;
  LD A() const { return b1 / (omega * omega); }
  LD B() const { return (b0 - 2 * zeta * omega * A()) / (omega * omega); }
  void At(LD ts, LD zs, LD vs, LD t, LD& z, LD& v) const {
    const LD wd = omega * std::sqrt(1 - zeta * zeta), s = t - ts;
    const LD y0 = zs - (A() * ts + B()), y1 = vs - A();
    const LD e = std::exp(-zeta * omega * s), c = std::cos(wd * s), sn = std::sin(wd * s);
    const LD y = e * (y0 * c + (y1 + zeta * omega * y0) / wd * sn);
    const LD dy = e * (y1 * c - (zeta * omega * y1 + omega * omega * y0) / wd * sn);
    z = A() * t + B() + y;
    v = A() + dy;
  }
  // |y_h|_E = sqrt(omega^2 y^2 + y'^2) of the free part at (ts, zs, vs)
  LD FreeEnergyNorm(LD ts, LD zs, LD vs) const {
    const LD y0 = zs - (A() * ts + B()), y1 = vs - A();
    return std::sqrt(omega * omega * y0 * y0 + y1 * y1);
  }
};

ModeExact Mode(int i) { return {kOmega[i], kZeta[i], kB0[i], kB1[i]}; }

// f_i += b0_i + b1_i t; counts its calls (an independent count of f). past t_fail, when
// armed, it throws StepFailure (kThrow) or adds NaN (kNonFinite).
enum class FailMode { kNone, kThrow, kNonFinite };

class RampForce final : public ForceTerm {
 public:
  std::string Name() const override { return "ramp"; }
  void AddForce(double t, const Vector&, const Vector&, Vector& f) const override {
    ++calls_;
    if (mode_ != FailMode::kNone && t > t_fail_) {
      if (mode_ == FailMode::kThrow) throw StepFailure("ramp: failed on purpose", t, -1);
      f[0] += std::numeric_limits<double>::quiet_NaN();
    }
    for (int i = 0; i < kDofs; ++i) f[i] += kB0[i] + kB1[i] * t;
  }
  // exact, and zero: f does not depend on q, v
  bool HasJacobian() const override { return true; }
  void Arm(FailMode mode, double t_fail) {
    mode_ = mode;
    t_fail_ = t_fail;
  }
  int64_t calls() const { return calls_; }

 private:
  FailMode mode_ = FailMode::kNone;
  double t_fail_ = 0.0;
  mutable int64_t calls_ = 0;
};

// f_i += -kappa q_i (a state-dependent force, so that a stale force or acceleration
// carried over a state change shows; with its Jacobian).
class Spring final : public ForceTerm {
 public:
  explicit Spring(double kappa) : kappa_(kappa) {}
  std::string Name() const override { return "spring"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    for (int i = 0; i < kDofs; ++i) f[i] -= kappa_ * q[i];
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector&, const Vector&, Triplets& dfdq, Triplets&) const override {
    for (int i = 0; i < kDofs; ++i) dfdq.emplace_back(i, i, -kappa_);
  }

 private:
  double kappa_;
};

// f = 0, with history (commits, time of the last commit): counts the commits, and every
// evaluation that reads a history committed after its own time or a commit that goes
// back in time (a trial point committed).
class HistoryProbe final : public ForceTerm {
 public:
  explicit HistoryProbe(double t0, double h) : t0_(t0), h_(h) {}
  std::string Name() const override { return "history_probe"; }
  void AddForce(double, const Vector&, const Vector&, Vector&) const override {}
  bool HasJacobian() const override { return true; }
  int HistorySize() const override { return 2; }
  void InitHistory(double* history) const override {
    history[0] = 0.0;
    history[1] = -std::numeric_limits<double>::infinity();
  }
  void AddForceWithHistory(double t, const Vector&, const Vector&, const double* history,
                           Vector&) const override {
    if (history[1] > t + 1e-9 * h_) ++violations_;
  }
  void CommitHistory(double t, const Vector&, const Vector&, double* history) const override {
    if (t < history[1]) ++violations_;
    const double k = (t - t0_) / h_;
    if (std::abs(k - std::round(k)) > 1e-6) ++off_grid_;
    history[0] += 1.0;
    history[1] = t;
    ++commits_;
  }
  int64_t commits() const { return commits_; }
  int64_t violations() const { return violations_; }
  int64_t off_grid() const { return off_grid_; }

 private:
  double t0_, h_;
  mutable int64_t commits_ = 0, violations_ = 0, off_grid_ = 0;
};

struct Problem {
  SecondOrderSystem sys;
  std::shared_ptr<RampForce> ramp;
  std::shared_ptr<HistoryProbe> probe;
};

Problem MakeProblem(bool with_history = false, double kappa = 0.0) {
  Problem p{SecondOrderSystem::ModalDiagonal(Vector::Map(kOmega, kDofs), Vector::Map(kZeta, kDofs)),
            std::make_shared<RampForce>(), nullptr};
  p.sys.AddForceTerm(p.ramp);
  if (kappa != 0.0) p.sys.AddForceTerm(std::make_shared<Spring>(kappa));
  if (with_history) {
    p.probe = std::make_shared<HistoryProbe>(kT0, kH);
    p.sys.AddForceTerm(p.probe);
  }
  return p;
}

State InitialState(double h = kH) {
  State s = MakeState(kDofs, kT0, h);
  for (int i = 0; i < kDofs; ++i) {
    s.q[i] = kQ0[i];
    s.v[i] = kV0[i];
  }
  return s;
}

// ---------------------------------------------------------------- the methods

enum class Family { kExact, kNewmark, kCvode, kIda };

struct ConformanceMethod {
  std::string name;
  Family family;
  int degree = 1;  // exact
  NewmarkForm form = NewmarkForm::kAcceleration;
  double alpha = 0.0;  // Newmark: HHT when < 0
  bool adams = false;  // CVODE

  std::unique_ptr<Integrator> Make() const {
    switch (family) {
      case Family::kExact: {
        ExactModalOptions o;
        o.degree = degree;
        return std::make_unique<ExactModal>(o);
      }
      case Family::kNewmark: {
        NewmarkOptions o = alpha < 0.0 ? NewmarkOptions::HHT(alpha) : NewmarkOptions();
        o.form = form;
        return std::make_unique<Newmark>(o);
      }
      case Family::kCvode:
        return std::make_unique<Cvode>(CvodeOptions{.adams = adams, .rtol = 1e-10, .atol = 1e-12});
      case Family::kIda:
        return std::make_unique<Ida>(IdaOptions{.rtol = 1e-10, .atol = 1e-12});
    }
    return nullptr;
  }
  // one internal step per grid step (exact, Newmark); CVODE and IDA adapt theirs
  bool fixed_grid() const { return family == Family::kExact || family == Family::kNewmark; }
  bool hht() const { return family == Family::kNewmark && alpha < 0.0; }
};

std::vector<ConformanceMethod> AllMethods() {
  std::vector<ConformanceMethod> m;
  for (int d = 0; d <= 3; ++d) m.push_back({"exact_m" + std::to_string(d), Family::kExact, d});
  for (double alpha : {0.0, -0.05})
    for (NewmarkForm f : {NewmarkForm::kTotal, NewmarkForm::kIncremental, NewmarkForm::kAcceleration})
      m.push_back({std::string(alpha < 0 ? "hht_" : "newmark_") + ToString(f), Family::kNewmark, 1,
                   f, alpha});
  m.push_back({"cvode_bdf", Family::kCvode});
  m.push_back({"cvode_adams", Family::kCvode, 1, NewmarkForm::kAcceleration, 0.0, true});
  m.push_back({"ida", Family::kIda});
  return m;
}

// the bound on max_i |z_i - z_i,exact| over n steps of h from (ts, zs, vs), per method;
// NaN where no bound is derived here (HHT: its order is checked instead).
double ErrorBound(const ConformanceMethod& m, int64_t n, double h, double ts, const double* zs,
                  const double* vs) {
  const double T = static_cast<double>(n) * h;
  double scale = 0.0, bound = 0.0;
  for (int i = 0; i < kDofs; ++i) {
    const ModeExact e = Mode(i);
    // |z| <= |z_p| + |y_h|_E / omega over the run (the free part decays in energy)
    const double amp = static_cast<double>(e.FreeEnergyNorm(ts, zs[i], vs[i]) / e.omega);
    scale = std::max(scale, amp + std::abs(static_cast<double>(e.A() * (ts + T) + e.B())) +
                                std::abs(static_cast<double>(e.B())));
    const double wd = kOmega[i] * std::sqrt(1.0 - kZeta[i] * kZeta[i]);
    if (m.family == Family::kExact && m.degree == 0) {
      // p held at its start value errs by at most |b1| h; the response to a force error
      // e(s) is int g(t - s) e(s) ds with |g| <= 1/omega_d: at most T |b1| h / omega_d
      bound = std::max(bound, T * std::abs(kB1[i]) * h / wd);
    }
    if (m.family == Family::kNewmark && !m.hht()) {
      // average acceleration = the trapezoidal rule on y = (z, z'), exact for the
      // particular part (linear in t). on the free part, in the energy norm |y|_E (where
      // A = [0 w; -w -2 zeta w] is dissipative, so the step is a contraction), the local
      // error is h^3/12 |A^3 y| <= h^3/12 (w (1 + 2 zeta))^3 |y|_E: summed over n steps,
      // divided by w for z. twice that for the O(h^4) terms.
      const double w = kOmega[i] * (1.0 + 2.0 * kZeta[i]);
      bound = std::max(bound, 2.0 * static_cast<double>(n) * h * h * h / 12.0 * w * w * w * amp);
    }
  }
  switch (m.family) {
    case Family::kExact:
      // round-off: the transfer coefficients carry <= 2e-15 relative error
      // (test_exact_modal), the update a few eps, per step: n (2e-15 + 4 eps) |z|, ten
      // times that. m >= 1 interpolates the linear force exactly: nothing else.
      return bound + 10.0 * static_cast<double>(n) * (2e-15 + 4.0 * kEps) * scale;
    case Family::kNewmark:
      if (m.hht()) return std::numeric_limits<double>::quiet_NaN();
      // plus round-off, the total form's the largest: q rounded at eps |q| becomes
      // gamma/(beta h) eps |q| of velocity per step, moving q by that times T per step
      return bound + static_cast<double>(n) * 2.0 / h * kEps * scale * T * 10.0;
    case Family::kCvode:
    case Family::kIda:
      // rtol 1e-10 bounds local errors; the global error over ~ 1e3 steps may exceed it
      // by 10-100 (CVODE guide §2.1). 1000 rtol, as tests/test_sundials.cpp.
      return 1e-7 * scale;
  }
  return 0.0;
}

// max_i |z_i - exact| at the state, the run started from (ts, zs, vs).
double Error(const State& s, double ts, const double* zs, const double* vs) {
  double err = 0.0;
  for (int i = 0; i < kDofs; ++i) {
    LD z, v;
    Mode(i).At(ts, zs[i], vs[i], s.time(), z, v);
    err = std::max(err, static_cast<double>(std::fabs(s.q[i] - z)));
  }
  return err;
}

// gtest prints a parameter that fails by this (not its bytes)
void PrintTo(const ConformanceMethod& m, std::ostream* os) { *os << m.name; }

class Conformance : public ::testing::TestWithParam<ConformanceMethod> {};

// ---------------------------------------------------------------- AdvanceTo

TEST_P(Conformance, AdvanceToReachesTheGridPointOnTheClosedForm) {
  const ConformanceMethod& m = GetParam();
  Problem p = MakeProblem();
  const int64_t n_end = 400;
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  for (int64_t n : {int64_t{0}, int64_t{1}, int64_t{8}, int64_t{58}, int64_t{200}, n_end}) {
    integ->AdvanceTo(s, n);
    SCOPED_TRACE("n = " + std::to_string(n));
    ASSERT_EQ(s.n, n);
    EXPECT_EQ(s.t0, kT0);  // the grid is t0 + n h: neither is touched
    EXPECT_EQ(s.h, kH);
    const double bound = ErrorBound(m, n, kH, kT0, kQ0, kV0);
    if (!std::isnan(bound)) {
      EXPECT_LE(Error(s, kT0, kQ0, kV0), bound);
    }
    // state.a solves M a = f - C v - K q at the point (HHT's a balances the alpha-
    // shifted equation instead). Newmark's to its iteration tolerance, 1e-12 of |f|:
    // 1e-10 of max(|f|, |K q|) allows the round-off of the sums.
    if (!m.hht()) {
      for (int i = 0; i < kDofs; ++i) {
        const double f = kB0[i] + kB1[i] * s.time(), kq = kOmega[i] * kOmega[i] * s.q[i];
        const double a = f - 2.0 * kZeta[i] * kOmega[i] * s.v[i] - kq;
        EXPECT_NEAR(s.a[i], a, 1e-10 * std::max({std::abs(f), std::abs(kq), 1.0})) << "dof " << i;
      }
    }
  }
  std::printf("[ accuracy ] %-22s max|z - exact| = %.3e m at n = %lld (bound %.3e m)\n",
              m.name.c_str(), Error(s, kT0, kQ0, kV0), static_cast<long long>(n_end),
              ErrorBound(m, n_end, kH, kT0, kQ0, kV0));
  // a call for the step it is at changes nothing
  const State at = s;
  integ->AdvanceTo(s, n_end);
  EXPECT_EQ(s.n, n_end);
  EXPECT_TRUE(s.q == at.q && s.v == at.v);
  // one call to n_end takes the same steps as the calls in chunks
  auto one = m.Make();
  State s1 = InitialState();
  one->Initialize(p.sys, s1);
  one->AdvanceTo(s1, n_end);
  EXPECT_TRUE(s1.q == s.q && s1.v == s.v) << "one call and chunks differ";
  if (m.hht()) {
    // HHT: second order (Hilber, Hughes & Taylor 1977): halving h quarters the error
    auto half = m.Make();
    State s2 = InitialState(kH / 2);
    half->Initialize(p.sys, s2);
    half->AdvanceTo(s2, 2 * n_end);
    const double e1 = Error(s, kT0, kQ0, kV0), e2 = Error(s2, kT0, kQ0, kV0);
    EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2) << e1 << " " << e2;
  }
}

// ---------------------------------------------------------------- failure

void ExpectFailureLeavesTheLastGridPoint(const ConformanceMethod& m, FailMode mode) {
  // f fails past t0 + 100.3 h: in grid step 101, or (m = 0, which uses p at the step
  // start only) at the start of step 102
  const int64_t n_fail = 100;
  const int64_t n_last = (m.family == Family::kExact && m.degree == 0) ? n_fail + 1 : n_fail;
  Problem ref_p = MakeProblem();
  auto ref = m.Make();
  State r = InitialState();
  ref->Initialize(ref_p.sys, r);
  ref->AdvanceTo(r, n_last);

  Problem p = MakeProblem();
  p.ramp->Arm(mode, kT0 + (static_cast<double>(n_fail) + 0.3) * kH);
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  try {
    integ->AdvanceTo(s, 300);
    ADD_FAILURE() << "no StepFailure";
  } catch (const StepFailure& e) {
    EXPECT_GE(e.time(), r.time()) << e.what();
  }
  EXPECT_EQ(s.n, n_last);
  EXPECT_TRUE(s.q == r.q && s.v == r.v) << "q " << s.q.transpose() << " / " << r.q.transpose();
  // state.a at that point solves the equation of motion (HHT: its own, see above; m = 0
  // stops at a point where f itself fails, so a cannot be had there)
  const bool f_fails_at_the_point = m.family == Family::kExact && m.degree == 0;
  if (!m.hht() && !f_fails_at_the_point) {
    ASSERT_EQ(s.a.size(), kDofs);
    for (int i = 0; i < kDofs; ++i) {
      const double f = kB0[i] + kB1[i] * s.time(), kq = kOmega[i] * kOmega[i] * s.q[i];
      EXPECT_NEAR(s.a[i], f - 2.0 * kZeta[i] * kOmega[i] * s.v[i] - kq,
                  1e-10 * std::max({std::abs(f), std::abs(kq), 1.0}));
    }
  }
  // a later call for the same step reports that point, unchanged (m = 0: f fails there
  // again, a StepFailure)
  if (f_fails_at_the_point)
    EXPECT_THROW(integ->AdvanceTo(s, s.n), StepFailure);
  else
    integ->AdvanceTo(s, s.n);
  EXPECT_EQ(s.n, n_last);
  EXPECT_TRUE(s.q == r.q && s.v == r.v);
  // with the cause gone the run continues from it, on the closed form
  p.ramp->Arm(FailMode::kNone, 0.0);
  integ->AdvanceTo(s, 300);
  EXPECT_EQ(s.n, 300);
  const double bound = ErrorBound(m, 300, kH, kT0, kQ0, kV0);
  if (!std::isnan(bound)) {
    EXPECT_LE(Error(s, kT0, kQ0, kV0), bound);
  }
  EXPECT_TRUE(std::isfinite(s.q.sum()) && std::isfinite(s.v.sum()) && std::isfinite(s.a.sum()));
}

TEST_P(Conformance, ThrowingForceLeavesTheLastGridPoint) {
  ExpectFailureLeavesTheLastGridPoint(GetParam(), FailMode::kThrow);
}

TEST_P(Conformance, NonFiniteForceLeavesTheLastGridPoint) {
  ExpectFailureLeavesTheLastGridPoint(GetParam(), FailMode::kNonFinite);
}

// ---------------------------------------------------------------- a state changed outside

TEST_P(Conformance, StateChangedOutsideIsNoticed) {
  const ConformanceMethod& m = GetParam();
  const int64_t n_jump = 150, n_end = 400;
  const double dq[kDofs] = {0.004, -0.003}, dv[kDofs] = {-0.8, 0.6};  // an impact's jump
  // (a) with a state-dependent force (-kappa q, kappa = omega_1^2 / 4): the steps after
  // the jump are those of a fresh integrator started from the jumped state; anything
  // carried over (a, f at the step start, nodal forces) would show
  {
    Problem p = MakeProblem(false, 0.25 * kOmega[0] * kOmega[0]);
    auto integ = m.Make();
    State s = InitialState();
    integ->Initialize(p.sys, s);
    integ->AdvanceTo(s, n_jump);
    for (int i = 0; i < kDofs; ++i) {
      s.q[i] += dq[i];
      s.v[i] += dv[i];
    }
    State f = s;  // the same state, low parts included (a is recomputed by both)
    auto fresh = m.Make();
    fresh->Initialize(p.sys, f);
    integ->AdvanceTo(s, n_end);
    fresh->AdvanceTo(f, n_end);
    EXPECT_EQ(s.n, n_end);
    const double d = (s.q - f.q).cwiseAbs().maxCoeff();
    // bit for bit where the integrator is restarted the same way; CVODE, IDA: the same
    // re-initialisation, within their tolerance (1e-10 of the jump's 0.8 m/s over 0.25 s)
    if (m.fixed_grid())
      EXPECT_EQ(d, 0.0) << s.q.transpose() << " / " << f.q.transpose();
    else
      EXPECT_LE(d, 1e-7 * 0.8 * 0.25);
  }
  // (b) on (1): the closed form from the jumped state
  Problem p = MakeProblem();
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  integ->AdvanceTo(s, n_jump);
  double zs[kDofs], vs[kDofs];
  for (int i = 0; i < kDofs; ++i) {
    s.q[i] += dq[i];
    s.v[i] += dv[i];
    zs[i] = s.q[i];
    vs[i] = s.v[i];
  }
  const double ts = s.time();
  integ->AdvanceTo(s, n_end);
  const double bound = ErrorBound(m, n_end - n_jump, kH, ts, zs, vs);
  if (!std::isnan(bound)) {
    EXPECT_LE(Error(s, ts, zs, vs), bound);
  }
  // a stale start (the motion without the jump) is far off: the check has teeth
  EXPECT_GT(Error(s, kT0, kQ0, kV0), 1e-4);
}

// ---------------------------------------------------------------- history

TEST_P(Conformance, HistoryIsCommittedOncePerAcceptedStep) {
  const ConformanceMethod& m = GetParam();
  Problem p = MakeProblem(true);
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  ASSERT_EQ(s.history.size(), 2);
  EXPECT_EQ(s.history[0], 0.0);
  integ->AdvanceTo(s, 120);
  integ->AdvanceTo(s, 300);
  EXPECT_EQ(p.probe->violations(), 0) << "a trial read a later commit, or a commit went back";
  // every accepted (internal) step commits once: trials never do
  EXPECT_EQ(p.probe->commits(), integ->stats().steps);
  if (m.fixed_grid()) {
    EXPECT_EQ(p.probe->commits(), 300);
    EXPECT_EQ(p.probe->off_grid(), 0);
  }
  // the state carries the committed history; the last commit is the returned point
  EXPECT_EQ(s.history[0], static_cast<double>(p.probe->commits()));
  EXPECT_NEAR(s.history[1], s.time(), 1e-9 * kH);
  // and the motion is that of (1): the probe adds no force
  const double bound = ErrorBound(m, 300, kH, kT0, kQ0, kV0);
  if (!std::isnan(bound)) {
    EXPECT_LE(Error(s, kT0, kQ0, kV0), bound);
  }
}

// ---------------------------------------------------------------- stats

TEST_P(Conformance, StatsCountWhatTheMethodDoes) {
  const ConformanceMethod& m = GetParam();
  Problem p = MakeProblem();
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  const int64_t n = 250;
  integ->AdvanceTo(s, 100);
  integ->AdvanceTo(s, n);
  const IntegratorStats& st = integ->stats();
  // every evaluation of f goes through the term: an independent count
  EXPECT_EQ(st.force_evals, p.ramp->calls());
  EXPECT_EQ(st.events, 0);  // no switching functions
  switch (m.family) {
    case Family::kExact:
      EXPECT_EQ(st.steps, n);
      EXPECT_EQ(st.rejected, 0);  // no halving: the iteration converges at once
      if (m.degree == 0) {
        // explicit: no iteration; p once per grid point (the start included)
        EXPECT_EQ(st.iterations, 0);
        EXPECT_EQ(st.force_evals, 1 + n);
      } else {
        // f depends on t only: the first sweep gives the nodal forces exactly, the
        // second (if the extrapolated guess was not already exact) changes nothing
        EXPECT_GE(st.iterations, n);
        EXPECT_LE(st.iterations, 2 * n);
        EXPECT_LE(st.max_iterations_in_step, 2);
        // m nodes per sweep, p at theta = 0 reused from the last step, 1 at the start
        EXPECT_EQ(st.force_evals, 1 + m.degree * st.iterations);
      }
      break;
    case Family::kNewmark: {
      EXPECT_EQ(st.steps, n);
      EXPECT_EQ(st.rejected, 0);
      // linear in the unknowns (f(t) only): Newton converges in one solve per step,
      // with one Jacobian; f at the predictor and at the iterate per step, once at the
      // start (a), and once more at the start when the form keeps f_n (HHT, incremental)
      EXPECT_EQ(st.iterations, n);
      EXPECT_EQ(st.max_iterations_in_step, 1);
      EXPECT_EQ(st.jacobian_evals, n);
      const bool keeps_fn = m.hht() || m.form == NewmarkForm::kIncremental;
      EXPECT_EQ(st.force_evals, 1 + (keeps_fn ? 1 : 0) + 2 * n);
      break;
    }
    case Family::kCvode:
    case Family::kIda:
      // every grid point is a stop time that ends an internal step
      EXPECT_GE(st.steps, n);
      // each step takes at least one Newton iteration, each iteration one f
      EXPECT_GE(st.iterations, st.steps);
      EXPECT_GE(st.force_evals, st.iterations);
      // a Jacobian is only formed to be used
      EXPECT_GE(st.jacobian_evals, 1);
      EXPECT_LE(st.jacobian_evals, st.iterations);
      EXPECT_LT(st.rejected, st.steps);
      break;
  }
}

// ---------------------------------------------------------------- allocations

TEST_P(Conformance, StepsDoNotAllocate) {
#ifndef RQ_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted here (AddressSanitizer owns it, or not glibc)";
#else
  {
    g_count_allocations = true;
    auto* probe = new std::vector<int>(100);
    g_count_allocations = false;
    delete probe;
    if (g_allocations.load() == 0) GTEST_SKIP() << "malloc is not interposed";
  }
  const ConformanceMethod& m = GetParam();
  Problem p = MakeProblem(false, 0.25 * kOmega[0] * kOmega[0]);
  auto integ = m.Make();
  State s = InitialState();
  integ->Initialize(p.sys, s);
  integ->AdvanceTo(s, 50);  // warm-up: workspaces sized, first factorisations made
  const int64_t steps = 300;
  const IntegratorStats before = integ->stats();
  g_allocations = 0;
  g_count_allocations = true;
  for (int64_t k = 1; k <= steps; ++k) integ->AdvanceTo(s, 50 + k);
  g_count_allocations = false;
  const long count = g_allocations.load();
  const IntegratorStats& after = integ->stats();
  std::printf(
      "[ allocs   ] %-22s %ld allocations in %lld grid steps (%lld internal steps, %lld "
      "Jacobians, %lld f)\n",
      m.name.c_str(), count, static_cast<long long>(steps),
      static_cast<long long>(after.steps - before.steps),
      static_cast<long long>(after.jacobian_evals - before.jacobian_evals),
      static_cast<long long>(after.force_evals - before.force_evals));
  // CVODE and IDA included: their Jacobians are refilled in place once the pattern is set
  // (sundials_cvode.cpp, sundials_ida.cpp Refill), and SUNDIALS allocates nothing per step
  EXPECT_EQ(count, 0);
#endif
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, Conformance, ::testing::ValuesIn(AllMethods()),
                         [](const auto& info) { return info.param.name; });

// ---------------------------------------------------------------- defaults

// Newmark's default form is the acceleration form (the total form fails by round-off
// at small steps, seed §6.1), in the options and in a study file without "form".
TEST(ConformanceDefaults, NewmarkDefaultsToTheAccelerationForm) {
  EXPECT_EQ(NewmarkOptions().form, NewmarkForm::kAcceleration);
  EXPECT_EQ(Newmark().options().form, NewmarkForm::kAcceleration);
  const nlohmann::json plain = nlohmann::json::parse(R"({ "method": "newmark", "dt_s": 1e-4 })");
  const nlohmann::json total =
      nlohmann::json::parse(R"({ "method": "newmark", "dt_s": 1e-4, "form": "total" })");
  JsonObject obj(plain, "study.json", "/integrator");
  const IntegratorConfig c = ParseIntegratorConfig(obj);
  EXPECT_EQ(c.newmark.form, NewmarkForm::kAcceleration);
  EXPECT_EQ(c.Label(), "newmark-acceleration");
  JsonObject total_obj(total, "study.json", "/integrator");
  EXPECT_EQ(ParseIntegratorConfig(total_obj).newmark.form, NewmarkForm::kTotal);
}

}  // namespace
}  // namespace rq
