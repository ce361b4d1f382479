// tests/test_sundials.cpp: the CVODE and IDA adapters against independent answers:
// closed-form free vibration (SDOF and a coupled 2-DOF through its generalized eigen
// decomposition), CVODE and IDA agreeing on contact problems, fixed-step mode against
// the backward Euler recursion and its observed order, exceptions crossing the C
// callbacks, and the counters.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/force_terms.h"
#include "core/types.h"
#include "solvers/sundials_cvode.h"
#include "solvers/sundials_ida.h"

namespace rq {
namespace {


// ---------------------------------------------------------------------------------
// closed forms and helpers

// free vibration of q'' + 2 zeta omega q' + omega^2 q = 0, zeta < 1 (Chopra §2.2).
struct Free {
  double omega, zeta, q0, v0;
  double wd() const { return omega * std::sqrt(1.0 - zeta * zeta); }
  double q(double t) const {
    return std::exp(-zeta * omega * t) *
           (q0 * std::cos(wd() * t) + (v0 + zeta * omega * q0) / wd() * std::sin(wd() * t));
  }
  double v(double t) const {
    return std::exp(-zeta * omega * t) *
           (v0 * std::cos(wd() * t) -
            (zeta * omega * v0 + omega * omega * q0) / wd() * std::sin(wd() * t));
  }
  double a(double t) const { return -2.0 * zeta * omega * v(t) - omega * omega * q(t); }
};

struct Config {
  std::string name;
  std::function<std::unique_ptr<Integrator>()> make;
};

// the five adaptive configurations at rtol = 1e-10, atol = 1e-12.
std::vector<Config> TightConfigs() {
  return {
      {"cvode_bdf_dense",
       [] { return std::make_unique<Cvode>(CvodeOptions{.rtol = 1e-10, .atol = 1e-12}); }},
      {"cvode_adams",
       [] {
         return std::make_unique<Cvode>(CvodeOptions{.adams = true, .rtol = 1e-10, .atol = 1e-12});
       }},
      {"cvode_bdf_klu",
       [] {
         return std::make_unique<Cvode>(CvodeOptions{.sparse = true, .rtol = 1e-10, .atol = 1e-12});
       }},
      {"ida_dense", [] { return std::make_unique<Ida>(IdaOptions{.rtol = 1e-10, .atol = 1e-12}); }},
      {"ida_klu",
       [] {
         return std::make_unique<Ida>(IdaOptions{.sparse = true, .rtol = 1e-10, .atol = 1e-12});
       }},
  };
}

SecondOrderSystem Sdof(double omega, double zeta) {
  return SecondOrderSystem::ModalDiagonal(Vector::Constant(1, omega), Vector::Constant(1, zeta));
}

// f_i += -k q_i with no Jacobian: the adapters must fall back to difference quotients.
class SpringWithoutJacobian final : public ForceTerm {
 public:
  SpringWithoutJacobian(int dof, double k) : dof_(dof), k_(k) {}
  std::string Name() const override { return "spring_without_jacobian"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    f[dof_] -= k_ * q[dof_];
  }

 private:
  int dof_;
  double k_;
};

// a contact between dof i and dof j (j ahead of i by the gap): when q_i - q_j exceeds
// the gap, f_i -= k pen, f_j += k pen. it couples two otherwise uncoupled modes, so its
// Jacobian adds entries outside the pattern of M, C, K once the contact closes.
class RelativeGapSpring final : public ForceTerm {
 public:
  RelativeGapSpring(int i, int j, double k, double gap) : i_(i), j_(j), k_(k), gap_(gap) {}
  std::string Name() const override { return "relative_gap_spring"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    const double pen = q[i_] - q[j_] - gap_;
    if (pen > 0.0) {
      f[i_] -= k_ * pen;
      f[j_] += k_ * pen;
    }
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector& q, const Vector&, Triplets& dfdq,
                   Triplets&) const override {
    if (q[i_] - q[j_] - gap_ <= 0.0) return;
    dfdq.emplace_back(i_, i_, -k_);
    dfdq.emplace_back(i_, j_, k_);
    dfdq.emplace_back(j_, i_, k_);
    dfdq.emplace_back(j_, j_, -k_);
  }

 private:
  int i_, j_;
  double k_, gap_;
};

// a force term's own exception type, to check that it arrives unchanged.
class ForceBlewUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// f = 0 until t > t_fail, then AddForce (or AddJacobian) throws ForceBlewUp. with
// `once`, it throws a single time and is harmless afterwards.
class ThrowingForce final : public ForceTerm {
 public:
  ThrowingForce(double t_fail, bool from_jacobian, bool once)
      : t_fail_(t_fail), from_jacobian_(from_jacobian), once_(once) {}
  std::string Name() const override { return "throwing"; }
  void AddForce(double t, const Vector&, const Vector&, Vector&) const override {
    if (!from_jacobian_) MaybeThrow(t);
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double t, const Vector&, const Vector&, Triplets&, Triplets&) const override {
    if (from_jacobian_) MaybeThrow(t);
  }
  int throws() const { return throws_; }

 private:
  void MaybeThrow(double t) const {
    if (t <= t_fail_ || (once_ && throws_ > 0)) return;
    ++throws_;
    throw ForceBlewUp("force blew up at t=" + std::to_string(t));
  }
  double t_fail_;
  bool from_jacobian_, once_;
  mutable int throws_ = 0;
};

// counts the evaluations of f the adapter makes.
class CountingForce final : public ForceTerm {
 public:
  std::string Name() const override { return "counting"; }
  void AddForce(double, const Vector&, const Vector&, Vector&) const override { ++calls_; }
  bool HasJacobian() const override { return true; }
  int64_t calls() const { return calls_; }

 private:
  mutable int64_t calls_ = 0;
};

// f_0 += -k q_0, but the Jacobian it reports has the wrong sign (+k): Newton's
// iteration matrix is then wrong and diverges once h^2 k >> 1.
class WrongJacobianSpring final : public ForceTerm {
 public:
  explicit WrongJacobianSpring(double k) : k_(k) {}
  std::string Name() const override { return "wrong_jacobian_spring"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    f[0] -= k_ * q[0];
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector&, const Vector&, Triplets& dfdq, Triplets&) const override {
    dfdq.emplace_back(0, 0, +k_);
  }

 private:
  double k_;
};

// runs `integ` over grid steps 1..n_steps, calling `at` at every grid point.
void RunGrid(Integrator& integ, const SecondOrderSystem& sys, State& s, int64_t n_steps,
             const std::function<void(const State&)>& at) {
  integ.Initialize(sys, s);
  for (int64_t k = s.n + 1; k <= n_steps; ++k) {
    integ.AdvanceTo(s, k);
    at(s);
  }
}

// ---------------------------------------------------------------------------------
// (1) SDOF free vibration against its closed form, five configurations

// tolerance: every step keeps the local error below rtol |y| + atol (1e-10 relative);
// for a stable oscillator the global error grows roughly linearly with the number of
// steps taken (about 500 per period here), so over 5 periods it may exceed rtol by a
// factor of 10-100 (CVODE user guide §2.1: the tolerances bound local, not global,
// errors). 1e-7 relative to the amplitude allows 1000 rtol; a wrong Jacobian block,
// a sign error or a missed re-initialisation gives errors of order 1.
constexpr double kFreeVibrationRelTol = 1e-7;

class SdofFreeVibration : public ::testing::TestWithParam<double> {};

TEST_P(SdofFreeVibration, MatchesClosedFormForEveryConfiguration) {
  const double zeta = GetParam();
  const Free exact{2.0 * kPi, zeta, 0.01, 0.05};  // 1 Hz, q0 = 1 cm, v0 = 5 cm/s
  const double amp = std::hypot(exact.q0, exact.v0 / exact.omega);
  const SecondOrderSystem sys = Sdof(exact.omega, zeta);
  for (const Config& c : TightConfigs()) {
    SCOPED_TRACE(c.name);
    auto integ = c.make();
    State s = MakeState(1, 0.0, 0.01);
    s.q << exact.q0;
    s.v << exact.v0;
    double eq = 0.0, ev = 0.0, ea = 0.0;
    RunGrid(*integ, sys, s, 500, [&](const State& st) {
      const double t = st.time();
      eq = std::max(eq, std::abs(st.q[0] - exact.q(t)));
      ev = std::max(ev, std::abs(st.v[0] - exact.v(t)));
      ea = std::max(ea, std::abs(st.a[0] - exact.a(t)));
    });
    EXPECT_EQ(s.n, 500);
    EXPECT_NEAR(s.time(), 5.0, 1e-12);
    EXPECT_LT(eq, kFreeVibrationRelTol * amp);
    EXPECT_LT(ev, kFreeVibrationRelTol * amp * exact.omega);
    // a = -2 zeta omega v - omega^2 q exactly at the returned (q, v): its error is
    // that of q and v scaled by omega^2
    EXPECT_LT(ea, 2.0 * kFreeVibrationRelTol * amp * exact.omega * exact.omega);
  }
}

INSTANTIATE_TEST_SUITE_P(UndampedAndDamped, SdofFreeVibration, ::testing::Values(0.0, 0.05));

// the difference-quotient Jacobian (dense only): a spring without a Jacobian adds
// k = 3 omega0^2, so the closed form has omega = 2 omega0.
TEST(SundialsDifferenceQuotients, SpringWithoutJacobianMatchesClosedForm) {
  const double omega0 = 2.0 * kPi;
  SecondOrderSystem sys = Sdof(omega0, 0.0);
  sys.AddForceTerm(std::make_shared<SpringWithoutJacobian>(0, 3.0 * omega0 * omega0));
  const Free exact{2.0 * omega0, 0.0, 0.01, 0.0};
  std::vector<Config> configs = {TightConfigs()[0], TightConfigs()[1], TightConfigs()[3]};
  for (const Config& c : configs) {
    SCOPED_TRACE(c.name);
    auto integ = c.make();
    State s = MakeState(1, 0.0, 0.01);
    s.q << exact.q0;
    double eq = 0.0;
    RunGrid(*integ, sys, s, 250,
            [&](const State& st) { eq = std::max(eq, std::abs(st.q[0] - exact.q(st.time()))); });
    // same reasoning as kFreeVibrationRelTol (5 periods of the 2 Hz oscillator)
    EXPECT_LT(eq, kFreeVibrationRelTol * exact.q0);
    EXPECT_GT(integ->stats().jacobian_evals, 0);
  }
}

// ---------------------------------------------------------------------------------
// (2) a general 2-DOF system (full M, coupled K, Rayleigh C) against its modal
// closed form from the generalized eigenproblem K phi = omega^2 M phi

TEST(SundialsGeneralSystem, TwoDofMatchesModalClosedForm) {
  Matrix m(2, 2), k(2, 2);
  m << 2.0, 0.5, 0.5, 1.0;                // kg, SPD and not diagonal: exercises M^-1
  k << 600.0, -200.0, -200.0, 400.0;      // N/m
  const double alpha = 0.2, beta = 1e-3;  // Rayleigh C = alpha M + beta K
  const Matrix damping = alpha * m + beta * k;
  const SecondOrderSystem sys(m.sparseView(), damping.sparseView(), k.sparseView());
  Vector q0(2), v0(2);
  q0 << 0.01, -0.02;
  v0 << 0.1, 0.0;

  // closed form: mass-normalised modes phi (phi^T M phi = I), uncoupled by Rayleigh C
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ges(k, m);
  const Matrix phi = ges.eigenvectors();
  const Vector eta0 = phi.transpose() * m * q0, etad0 = phi.transpose() * m * v0;
  std::vector<Free> modes;
  for (int i = 0; i < 2; ++i) {
    const double w = std::sqrt(ges.eigenvalues()[i]);
    modes.push_back({w, (alpha / w + beta * w) / 2.0, eta0[i], etad0[i]});
  }
  auto q_exact = [&](double t) {
    Vector eta(2);
    for (int i = 0; i < 2; ++i) eta[i] = modes[i].q(t);
    return Vector(phi * eta);
  };
  const double amp = 0.03;  // m, bounds max |q| (checked below)

  for (const Config& c : TightConfigs()) {
    SCOPED_TRACE(c.name);
    auto integ = c.make();
    State s = MakeState(2, 0.0, 0.005);
    s.q = q0;
    s.v = v0;
    double eq = 0.0, qmax = 0.0;
    RunGrid(*integ, sys, s, 600, [&](const State& st) {  // 3 s, about 10 periods of mode 2
      eq = std::max(eq, (st.q - q_exact(st.time())).cwiseAbs().maxCoeff());
      qmax = std::max(qmax, st.q.cwiseAbs().maxCoeff());
    });
    EXPECT_LT(qmax, amp);
    // as kFreeVibrationRelTol: 1000 rtol relative to the amplitude
    EXPECT_LT(eq, kFreeVibrationRelTol * amp);
    // state.a solves M a = f - C v - K q at the returned point
    const Vector residual = m * s.a + damping * s.v + k * s.q;
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-12 * (k * s.q).cwiseAbs().maxCoeff());
  }
}

// ---------------------------------------------------------------------------------
// (3) contact problems: two independent methods (CVODE's BDF/Adams on y' = g(y) and
// IDA's BDF on the residual form) agreeing with each other at tight tolerances, and
// with the exact piecewise solution where there is one

// f has a kink wherever a contact opens or closes, and the adapters do not locate
// them. between kinks the motion is smooth, and a run keeps the error of a
// free-vibration run, at most kFreeVibrationRelTol of the amplitude per smooth
// stretch; the stretches' errors carry over and add up, so a run with n kinks is
// allowed (n + 1) kFreeVibrationRelTol of max |q|, and two runs twice that from each
// other.
double KinkBound(int n_kinks) { return (n_kinks + 1) * kFreeVibrationRelTol; }

// Newton iterations per step of a run.
double IterationsPerStep(const IntegratorStats& s) {
  return static_cast<double>(s.iterations) / static_cast<double>(s.steps);
}

// the runs of TightConfigs() on one problem: q at every grid point, and the counters.
struct Runs {
  std::vector<Config> configs = TightConfigs();
  std::vector<std::vector<Vector>> q;
  std::vector<IntegratorStats> stats;
};

Runs RunAll(const SecondOrderSystem& sys, double h, int64_t n_steps) {
  Runs r;
  for (const Config& c : r.configs) {
    auto integ = c.make();
    State s = MakeState(sys.size(), 0.0, h);
    std::vector<Vector> qs;
    RunGrid(*integ, sys, s, n_steps, [&](const State& st) { qs.push_back(st.q); });
    r.q.push_back(std::move(qs));
    r.stats.push_back(integ->stats());
  }
  return r;
}

double MaxDiff(const std::vector<Vector>& a, const std::vector<Vector>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return d;
}

double MaxAbs(const std::vector<Vector>& a) {
  double d = 0.0;
  for (const Vector& x : a) d = std::max(d, x.cwiseAbs().maxCoeff());
  return d;
}

// every CVODE run against every IDA run; and the KLU runs, whose Jacobian must be the
// dense runs' Jacobian, needing the same Newton iterations per step (same matrices,
// so the same contraction; only round-off moves the step choices: observed within 2%,
// allowed 10%; a misplaced entry would cost convergence failures and extra iterations).
void ExpectAgreement(const Runs& r, double bound) {
  for (size_t i = 0; i < r.configs.size(); ++i)
    for (size_t j = 0; j < r.configs.size(); ++j) {
      if (r.configs[i].name.rfind("cvode", 0) != 0 || r.configs[j].name.rfind("ida", 0) != 0)
        continue;
      SCOPED_TRACE(r.configs[i].name + " vs " + r.configs[j].name);
      EXPECT_LT(MaxDiff(r.q[i], r.q[j]), bound);
    }
  const std::vector<std::pair<int, int>> dense_klu = {{0, 2}, {3, 4}};
  for (auto [d, k] : dense_klu) {
    SCOPED_TRACE(r.configs[d].name + " vs " + r.configs[k].name);
    EXPECT_NEAR(IterationsPerStep(r.stats[k]), IterationsPerStep(r.stats[d]),
                0.1 * IterationsPerStep(r.stats[d]));
  }
}

// modal SDOF, omega = 2 pi / 10, zeta = 0.1, gravity-like 9.8 N/kg towards a gap
// spring of 5e3 N/m at 3 cm: the mass bounces on the spring (light contact damping).
SecondOrderSystem GapSystem() {
  SecondOrderSystem sys = Sdof(2.0 * kPi / 10.0, 0.1);
  sys.AddForceTerm(std::make_shared<ConstantForce>(Vector::Constant(1, 9.8)));
  sys.AddForceTerm(std::make_shared<GapSpring>(0, 5e3, 0.03));
  return sys;
}

// the exact motion of GapSystem() from rest. it is linear in each regime (flight,
// contact), so each piece is a forced damped oscillator in closed form about its
// static position; the pieces switch where q = gap, located by bisection on the
// closed form to round-off.
struct Piece {
  double t0, q_static;
  Free free;  // q - q_static from t0
  double q(double t) const { return q_static + free.q(t - t0); }
  double v(double t) const { return free.v(t - t0); }
};

Piece MakeGapPiece(double t0, double q0, double v0, bool contact) {
  const double w0 = 2.0 * kPi / 10.0, c = 2.0 * 0.1 * w0, g = 9.8, k = 5e3, gap = 0.03;
  const double k_total = w0 * w0 + (contact ? k : 0.0);
  const double omega = std::sqrt(k_total);
  const double q_static = (g + (contact ? k * gap : 0.0)) / k_total;
  return {t0, q_static, Free{omega, c / (2.0 * omega), q0 - q_static, v0}};
}

struct ExactGap {
  std::vector<double> q;  // at grid points 1..n
  int kinks = 0;
};

ExactGap ExactGapMotion(double h, int64_t n) {
  const double gap = 0.03, scan = 1e-4;  // s; contacts last about 0.04 s, flights 0.15 s
  ExactGap ex;
  Piece p = MakeGapPiece(0.0, 0.0, 0.0, false);
  bool contact = false;
  double t = 0.0;
  auto side = [&](double tt) { return p.q(tt) - gap > 0.0; };
  for (int64_t k = 1; k <= n; ++k) {
    const double t_grid = h * static_cast<double>(k);
    for (double a = t; a < t_grid;) {
      double b = std::min(a + scan, t_grid);
      if (side(b) == contact) {
        a = b;
        continue;
      }
      while (b - a > 1e-15) {  // the crossing is in (a, b]
        const double m = 0.5 * (a + b);
        (side(m) != contact ? b : a) = m;
      }
      contact = !contact;
      ++ex.kinks;
      p = MakeGapPiece(b, gap, p.v(b), contact);
      a = b;
    }
    t = t_grid;
    ex.q.push_back(p.q(t_grid));
  }
  return ex;
}

TEST(SundialsContact, GapSpringMatchesThePiecewiseClosedFormAndCvodeAndIdaAgree) {
  const ExactGap exact = ExactGapMotion(0.01, 200);  // 2 s
  const Runs r = RunAll(GapSystem(), 0.01, 200);
  const double qmax = MaxAbs(r.q[0]);
  ASSERT_GT(qmax, 0.03) << "the mass must reach the gap spring for the test to mean anything";
  ASSERT_GE(exact.kinks, 10);
  const double bound = KinkBound(exact.kinks) * qmax;
  for (size_t i = 0; i < r.configs.size(); ++i) {
    SCOPED_TRACE(r.configs[i].name);
    double e = 0.0;
    for (size_t k = 0; k < exact.q.size(); ++k)
      e = std::max(e, std::abs(r.q[i][k][0] - exact.q[k]));
    EXPECT_LT(e, bound);
  }
  ExpectAgreement(r, 2.0 * bound);
}

// a contact between two modes: its Jacobian entries lie outside the pattern of M, C, K
// and appear only when the contact closes, so the KLU pattern has to grow mid-run.
// no closed form: the solvers must agree, with the kinks counted on the grid of the
// first run (a lower bound on the true count, so a tighter bound).
TEST(SundialsContact, ContactCouplingTwoModesGrowsTheSparsePatternAndSolversAgree) {
  Vector omega(2), zeta(2);
  omega << 2.0 * kPi * 0.5, 2.0 * kPi * 2.0;
  zeta << 0.02, 0.02;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(omega, zeta);
  Vector load(2);
  load << 2.0, 0.0;  // N/kg on mode 0 only: mode 1 moves only through the contact
  const double gap = 0.1;
  sys.AddForceTerm(std::make_shared<ConstantForce>(load));
  sys.AddForceTerm(std::make_shared<RelativeGapSpring>(0, 1, 2e3, gap));
  const Runs r = RunAll(sys, 0.01, 300);  // 3 s
  int kinks = 0;
  double q1max = 0.0;
  for (size_t k = 0; k < r.q[0].size(); ++k) {
    const Vector& q = r.q[0][k];
    q1max = std::max(q1max, std::abs(q[1]));
    if (k > 0) {
      const Vector& p = r.q[0][k - 1];
      kinks += (q[0] - q[1] > gap) != (p[0] - p[1] > gap);
    }
  }
  ASSERT_GT(q1max, 1e-4) << "the contact must close for the test to mean anything";
  ASSERT_GT(kinks, 0);
  ExpectAgreement(r, 2.0 * KinkBound(kinks) * MaxAbs(r.q[0]));
}

// the iteration matrices (3) of both adapters, block by block: a general system (full
// M: the M^-1 blocks), heavy Rayleigh damping (the C block: h C / M of order 1), a
// dashpot force term (the df/dv block: h c / m = 2) and a stiff contact held closed
// (the df/dq block: h^2 k (M^-1)_00 = 2.3), in fixed-step mode at h = 10 ms. the problem
// is linear while the contact stays closed, so with the exact Jacobian each step's
// corrector converges in one iteration plus at most one to confirm it: at most 2
// iterations per step. a block that is wrong by that much makes the corrector diverge
// (CV_CONV_FAILURE) or need 3 iterations and fail. the same run with the force terms'
// Jacobians hidden (the adapters' own differences of f in fixed-step mode) must need
// the same iterations (matrices equal to O(sqrt(eps)): allowed 10%) and reach the same
// states (both correctors converged to rtol = 1e-8: allowed 1e-6 of max |q|).
class WithoutJacobian final : public ForceTerm {
 public:
  explicit WithoutJacobian(std::shared_ptr<const ForceTerm> term) : term_(std::move(term)) {}
  std::string Name() const override { return term_->Name() + "_without_jacobian"; }
  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override {
    term_->AddForce(t, q, v, f);
  }

 private:
  std::shared_ptr<const ForceTerm> term_;
};

// f_i -= c v_i, with its Jacobian df/dv.
class Dashpot final : public ForceTerm {
 public:
  Dashpot(int dof, double c) : dof_(dof), c_(c) {}
  std::string Name() const override { return "dashpot"; }
  void AddForce(double, const Vector&, const Vector& v, Vector& f) const override {
    f[dof_] -= c_ * v[dof_];
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector&, const Vector&, Triplets&, Triplets& dfdv) const override {
    dfdv.emplace_back(dof_, dof_, -c_);
  }

 private:
  int dof_;
  double c_;
};

TEST(SundialsJacobian, IterationMatricesAreExactBlockByBlock) {
  Matrix m(2, 2), k(2, 2);
  m << 2.0, 0.5, 0.5, 1.0;                      // kg
  k << 600.0, -200.0, -200.0, 400.0;            // N/m
  const Matrix damping = 100.0 * m + 1e-3 * k;  // N s/m
  Vector load(2);
  load << 2000.0, 0.0;  // N: pushes dof 0 about 5 cm into the contact
  std::vector<std::shared_ptr<const ForceTerm>> terms = {std::make_shared<ConstantForce>(load),
                                                         std::make_shared<GapSpring>(0, 4e4, 0.02),
                                                         std::make_shared<Dashpot>(1, 200.0)};
  SecondOrderSystem analytic(m.sparseView(), damping.sparseView(), k.sparseView());
  SecondOrderSystem hidden(m.sparseView(), damping.sparseView(), k.sparseView());
  for (const auto& term : terms) {
    analytic.AddForceTerm(term);
    hidden.AddForceTerm(std::make_shared<WithoutJacobian>(term));
  }
  auto cvode = [](bool sparse) {
    return std::make_unique<Cvode>(CvodeOptions{.sparse = sparse, .fixed_step = true});
  };
  auto ida = [](bool sparse) {
    return std::make_unique<Ida>(IdaOptions{.sparse = sparse, .fixed_step = true});
  };
  struct Case {
    std::string name;
    std::unique_ptr<Integrator> with, without;
  };
  std::vector<Case> cases;
  cases.push_back({"cvode dense", cvode(false), cvode(false)});
  cases.push_back({"cvode klu", cvode(true), cvode(false)});
  cases.push_back({"ida dense", ida(false), ida(false)});
  cases.push_back({"ida klu", ida(true), ida(false)});
  for (Case& c : cases) {
    SCOPED_TRACE(c.name);
    State s1 = MakeState(2, 0.0, 0.01), s2 = MakeState(2, 0.0, 0.01);
    s1.q << 0.08, 0.04;  // m: about 1 cm from the static position, 6 cm into the contact
    s2.q = s1.q;
    double qmax = 0.0, diff = 0.0, pen_min = 1.0;
    c.with->Initialize(analytic, s1);
    c.without->Initialize(hidden, s2);
    for (int64_t n = 1; n <= 200; ++n) {
      c.with->AdvanceTo(s1, n);
      c.without->AdvanceTo(s2, n);
      qmax = std::max(qmax, s1.q.cwiseAbs().maxCoeff());
      diff = std::max(diff, (s1.q - s2.q).cwiseAbs().maxCoeff());
      pen_min = std::min(pen_min, s1.q[0] - 0.02);
    }
    ASSERT_GT(pen_min, 0.0) << "the contact must stay closed";
    const double it_with = IterationsPerStep(c.with->stats());
    const double it_without = IterationsPerStep(c.without->stats());
    EXPECT_LE(it_with, 2.0);
    EXPECT_NEAR(it_without, it_with, 0.1 * it_with);
    EXPECT_LT(diff, 1e-6 * qmax);
  }
}

// ---------------------------------------------------------------------------------
// (4) fixed-step mode

// backward Euler on y' = A y, A = [0 1; -omega^2 -2 zeta omega], computed here:
// y_{k+1} = (I - h A)^-1 y_k.
std::vector<Eigen::Vector2d> BackwardEuler(const Free& f, double h, int64_t n_steps) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -f.omega * f.omega, -2.0 * f.zeta * f.omega;
  const Eigen::Matrix2d step = (Eigen::Matrix2d::Identity() - h * a).inverse();
  std::vector<Eigen::Vector2d> ys{Eigen::Vector2d(f.q0, f.v0)};
  for (int64_t k = 0; k < n_steps; ++k) ys.push_back(step * ys.back());
  return ys;
}

// max |q - q_exact| over 1 s of the undamped 1 Hz oscillator at fixed step h; also
// checks that one internal step was taken per grid step.
double FixedStepError(Integrator& integ, double h) {
  const Free exact{2.0 * kPi, 0.0, 1.0, 0.0};
  const SecondOrderSystem sys = Sdof(exact.omega, exact.zeta);
  State s = MakeState(1, 0.0, h);
  s.q << exact.q0;
  const int64_t n = std::llround(1.0 / h);
  double e = 0.0;
  RunGrid(integ, sys, s, n,
          [&](const State& st) { e = std::max(e, std::abs(st.q[0] - exact.q(st.time()))); });
  EXPECT_EQ(integ.stats().steps, n) << integ.Name() << " at h=" << h;
  return e;
}

// observed order from errors at h and h/2, the last pair of a halving sequence.
double ObservedOrder(const std::function<std::unique_ptr<Integrator>()>& make) {
  double e_prev = 0.0, order = 0.0;
  for (double h : {0.01, 0.005, 0.0025, 0.00125}) {
    auto integ = make();
    const double e = FixedStepError(*integ, h);
    if (e_prev > 0.0) order = std::log2(e_prev / e);
    e_prev = e;
  }
  return order;
}

// what holds CVODE's step is documented in solvers/sundials_cvode.h. observed: the step
// is held exactly, and with the error test off CVODE's order selection never leaves
// order 1, whatever max_order: BDF and Adams alike are backward Euler. so the check is
// the backward Euler recursion itself. tolerance: the problem is linear and the
// iteration matrix I - h J is exact and current (h and the order never change), so
// Newton converges in one iteration up to round-off; 1e-10 of the amplitude covers a
// corrector stopped at the convergence test (0.1 rtol per step) over 100 steps.
TEST(SundialsFixedStep, CvodeHoldsTheStepAndIsBackwardEuler) {
  const Free exact{2.0 * kPi, 0.05, 0.01, 0.05};
  const SecondOrderSystem sys = Sdof(exact.omega, exact.zeta);
  const double h = 0.01;
  const auto be = BackwardEuler(exact, h, 100);
  for (bool adams : {false, true})
    for (int max_order : {0, 1, 2, 5}) {
      SCOPED_TRACE(std::string(adams ? "adams" : "bdf") + " max_order " +
                   std::to_string(max_order));
      Cvode cv(CvodeOptions{.adams = adams,
                            .rtol = 1e-10,
                            .atol = 1e-12,
                            .fixed_step = true,
                            .max_order = max_order});
      State s = MakeState(1, 0.0, h);
      s.q << exact.q0;
      s.v << exact.v0;
      double e = 0.0;
      RunGrid(cv, sys, s, 100, [&](const State& st) {
        e = std::max(e, std::abs(st.q[0] - be[st.n][0]));
        e = std::max(e, std::abs(st.v[0] - be[st.n][1]) / exact.omega);
      });
      EXPECT_EQ(cv.stats().steps, 100);
      EXPECT_EQ(cv.stats().rejected, 0);
      EXPECT_LT(e, 1e-10 * std::hypot(exact.q0, exact.v0 / exact.omega));
    }
}

// backward Euler is first order: observed order between h = 2.5 ms and 1.25 ms.
// tolerance: the error of backward Euler on the undamped oscillator is, to leading
// order, the amplitude loss 1 - exp(-omega^2 h t / 2), whose next term shifts the
// observed order by about omega^2 h T / 4 = 0.025 at h = 2.5 ms; 0.1 covers it.
TEST(SundialsFixedStep, CvodeObservedOrderIsOne) {
  for (bool adams : {false, true}) {
    const double order = ObservedOrder([adams] {
      return std::make_unique<Cvode>(
          CvodeOptions{.adams = adams, .rtol = 1e-10, .atol = 1e-12, .fixed_step = true});
    });
    EXPECT_NEAR(order, 1.0, 0.1) << (adams ? "adams" : "bdf");
  }
}

// IDA compares its error estimates at orders k-1, k, k+1 with each other, which the
// scaled weights do not change, so its order still rises on the fixed step. with
// max_order = 1 it is backward Euler (same tolerance reasoning as for CVODE).
TEST(SundialsFixedStep, IdaWithMaxOrderOneIsBackwardEuler) {
  const Free exact{2.0 * kPi, 0.05, 0.01, 0.05};
  const SecondOrderSystem sys = Sdof(exact.omega, exact.zeta);
  const double h = 0.01;
  const auto be = BackwardEuler(exact, h, 100);
  for (bool sparse : {false, true}) {
    SCOPED_TRACE(sparse ? "klu" : "dense");
    Ida ida(IdaOptions{
        .sparse = sparse, .rtol = 1e-10, .atol = 1e-12, .fixed_step = true, .max_order = 1});
    State s = MakeState(1, 0.0, h);
    s.q << exact.q0;
    s.v << exact.v0;
    double e = 0.0;
    RunGrid(ida, sys, s, 100, [&](const State& st) {
      e = std::max(e, std::abs(st.q[0] - be[st.n][0]));
      e = std::max(e, std::abs(st.v[0] - be[st.n][1]) / exact.omega);
    });
    EXPECT_EQ(ida.stats().steps, 100);
    EXPECT_LT(e, 1e-10 * std::hypot(exact.q0, exact.v0 / exact.omega));
  }
}

// IDA's first step is always backward Euler (order 1, local error O(h^2)) before the
// order rises; that single step's error dominates the global error at small h, so the
// observed order is 2 for max_order = 3 and the default 5 (observed 1.997 between
// 2.5 ms and 1.25 ms). tolerance 0.1: the higher-order steps' error, O(h^3) and
// smaller, shifts the ratio by O(omega h) = 0.01.
TEST(SundialsFixedStep, IdaObservedOrderIsTwo) {
  for (int max_order : {0, 3}) {
    const double order = ObservedOrder([max_order] {
      return std::make_unique<Ida>(
          IdaOptions{.rtol = 1e-10, .atol = 1e-12, .fixed_step = true, .max_order = max_order});
    });
    EXPECT_NEAR(order, 2.0, 0.1) << "max_order " << max_order;
  }
}

// a long run: far from t0 a step that ends on the stop time is exact only to a few
// ulp of t (t = 100 s: ulp = 1.4e-14, relative to h = 1e-3: 1.4e-11). both solvers
// must still take exactly one step of h per grid step.
TEST(SundialsFixedStep, BothHoldTheStepOverALongRun) {
  const SecondOrderSystem sys = Sdof(2.0 * kPi, 0.02);
  const double h = 1e-3;
  const int64_t n = 100000;  // 100 s
  std::vector<std::unique_ptr<Integrator>> solvers;
  solvers.push_back(std::make_unique<Cvode>(CvodeOptions{.fixed_step = true}));
  solvers.push_back(std::make_unique<Ida>(IdaOptions{.fixed_step = true}));
  for (auto& integ : solvers) {
    SCOPED_TRACE(integ->Name());
    State s = MakeState(1, 0.0, h);
    s.q << 0.01;
    integ->Initialize(sys, s);
    EXPECT_NO_THROW(integ->AdvanceTo(s, n));
    EXPECT_EQ(s.n, n);
    EXPECT_EQ(integ->stats().steps, n);
  }
}

// when Newton cannot converge at the fixed step, the run ends with a StepFailure that
// says so. the spring's Jacobian has the wrong sign: with h^2 k = 100 the corrector's
// contraction factor is about 2 and it diverges.
TEST(SundialsFixedStep, NewtonFailureAtTheFixedStepThrowsAClearStepFailure) {
  SecondOrderSystem sys = Sdof(1.0, 0.0);
  sys.AddForceTerm(std::make_shared<WrongJacobianSpring>(1e6));
  std::vector<std::pair<std::unique_ptr<Integrator>, std::string>> solvers;
  solvers.emplace_back(std::make_unique<Cvode>(CvodeOptions{.fixed_step = true}),
                       "CVODE could not hold the fixed step h=0.01 at t=");
  solvers.emplace_back(std::make_unique<Ida>(IdaOptions{.fixed_step = true}),
                       "IDA could not hold the fixed step h=0.01 at t=");
  for (auto& [integ, expected] : solvers) {
    SCOPED_TRACE(integ->Name());
    State s = MakeState(1, 0.0, 0.01);
    s.q << 0.01;
    integ->Initialize(sys, s);
    try {
      integ->AdvanceTo(s, 10);
      ADD_FAILURE() << "no StepFailure";
    } catch (const StepFailure& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_NE(what.find("CONV_FAIL"), std::string::npos) << what;
      EXPECT_EQ(e.step(), 1);
      EXPECT_EQ(s.n, 0);  // left at the last grid point reached
    }
  }
}

// ---------------------------------------------------------------------------------
// (5) exceptions thrown by force terms cross the C callbacks unchanged

TEST(SundialsExceptions, ForceTermExceptionArrivesAsTheOriginalType) {
  const Free exact{2.0 * kPi, 0.0, 0.01, 0.0};
  for (bool from_jacobian : {false, true})
    for (const Config& c : TightConfigs()) {
      SCOPED_TRACE(c.name + (from_jacobian ? " (jacobian)" : " (force)"));
      SecondOrderSystem sys = Sdof(exact.omega, 0.0);
      sys.AddForceTerm(std::make_shared<ThrowingForce>(0.5, from_jacobian, false));
      auto integ = c.make();
      State s = MakeState(1, 0.0, 0.01);
      s.q << exact.q0;
      integ->Initialize(sys, s);
      try {
        integ->AdvanceTo(s, 100);
        ADD_FAILURE() << "no exception";
      } catch (const ForceBlewUp& e) {
        EXPECT_EQ(std::string(e.what()).rfind("force blew up at t=", 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
      }
      // f is never evaluated past the next grid point (the stop time), so a throwing
      // f leaves the state at the last grid point not after t = 0.5 s; a Jacobian is
      // evaluated at the start of some later step. either way the state is the last
      // grid point reached, and valid there.
      if (!from_jacobian) {
        EXPECT_EQ(s.n, 50);
      }
      EXPECT_GE(s.n, 50);
      EXPECT_LT(s.n, 100);
      EXPECT_NEAR(s.q[0], exact.q(s.time()), kFreeVibrationRelTol * exact.q0);
    }
}

// after an exception the caller may continue: the adapter restarts from the state.
TEST(SundialsExceptions, RunContinuesFromTheStateAfterAnException) {
  const Free exact{2.0 * kPi, 0.0, 0.01, 0.0};
  for (const Config& c : TightConfigs()) {
    SCOPED_TRACE(c.name);
    SecondOrderSystem sys = Sdof(exact.omega, 0.0);
    auto term = std::make_shared<ThrowingForce>(0.3, false, true);
    sys.AddForceTerm(term);
    auto integ = c.make();
    State s = MakeState(1, 0.0, 0.01);
    s.q << exact.q0;
    integ->Initialize(sys, s);
    EXPECT_THROW(integ->AdvanceTo(s, 100), ForceBlewUp);
    EXPECT_EQ(term->throws(), 1);
    EXPECT_LT(s.n, 100);
    integ->AdvanceTo(s, 200);
    EXPECT_EQ(s.n, 200);
    EXPECT_NEAR(s.q[0], exact.q(s.time()), kFreeVibrationRelTol * exact.q0);
  }
}

// ---------------------------------------------------------------------------------
// (6) counters, re-initialisation, input errors, quiet failures

TEST(SundialsStats, CountersAreNonZeroAndConsistent) {
  for (const Config& c : TightConfigs()) {
    SCOPED_TRACE(c.name);
    SecondOrderSystem sys = Sdof(2.0 * kPi, 0.05);
    auto counter = std::make_shared<CountingForce>();
    sys.AddForceTerm(counter);
    auto integ = c.make();
    State s = MakeState(1, 0.0, 0.01);
    s.q << 0.01;
    integ->Initialize(sys, s);
    integ->AdvanceTo(s, 100);
    const IntegratorStats& st = integ->stats();
    // each of the 100 grid points is a stop time that ends an internal step
    EXPECT_GE(st.steps, 100);
    // every f the adapter asks for goes through the force terms: an independent count
    EXPECT_EQ(st.force_evals, counter->calls());
    // every Newton iteration evaluates f once; every step needs at least one iteration
    EXPECT_GE(st.iterations, st.steps);
    EXPECT_GE(st.force_evals, st.iterations);
    // a Jacobian is evaluated only to be used by at least one Newton iteration
    EXPECT_GE(st.jacobian_evals, 1);
    EXPECT_LE(st.jacobian_evals, st.iterations);
    // error test failures: no count to expect on a smooth run, but fewer than the steps
    EXPECT_LT(st.rejected, st.steps);
    // counters keep summing across calls and re-initialisations
    const IntegratorStats before = st;
    s.q[0] = 0.02;  // an external change: re-initialise
    integ->AdvanceTo(s, 150);
    EXPECT_GT(integ->stats().steps, before.steps);
    EXPECT_GT(integ->stats().force_evals, before.force_evals);
    EXPECT_EQ(integ->stats().force_evals, counter->calls());
  }
}

// a state changed between calls restarts the solver from it.
TEST(SundialsReinit, ExternallyChangedStateRestartsFromIt) {
  const Free exact{2.0 * kPi, 0.05, 0.01, 0.05};
  const SecondOrderSystem sys = Sdof(exact.omega, exact.zeta);
  const double amp = std::hypot(exact.q0, exact.v0 / exact.omega);
  for (const Config& c : TightConfigs()) {
    SCOPED_TRACE(c.name);
    auto integ = c.make();
    State s = MakeState(1, 0.0, 0.01);
    s.q << exact.q0;
    s.v << exact.v0;
    integ->Initialize(sys, s);
    integ->AdvanceTo(s, 100);
    // back to the initial conditions, 1 s later: the same motion shifted by 1 s
    s.q << exact.q0;
    s.v << exact.v0;
    integ->AdvanceTo(s, 250);
    EXPECT_NEAR(s.q[0], exact.q(s.time() - 1.0), kFreeVibrationRelTol * amp);
    EXPECT_NEAR(s.v[0], exact.v(s.time() - 1.0), kFreeVibrationRelTol * amp * exact.omega);
    // rewound to step 0 with the initial conditions
    s.n = 0;
    s.q << exact.q0;
    s.v << exact.v0;
    integ->AdvanceTo(s, 300);
    EXPECT_NEAR(s.q[0], exact.q(3.0), kFreeVibrationRelTol * amp);
  }
}

TEST(SundialsInput, SparseWithoutJacobianIsAnInputError) {
  SecondOrderSystem sys = Sdof(1.0, 0.0);
  sys.AddForceTerm(std::make_shared<SpringWithoutJacobian>(0, 1.0));
  State s = MakeState(1, 0.0, 0.01);
  std::vector<std::unique_ptr<Integrator>> solvers;
  solvers.push_back(std::make_unique<Cvode>(CvodeOptions{.sparse = true}));
  solvers.push_back(std::make_unique<Ida>(IdaOptions{.sparse = true}));
  for (auto& integ : solvers) {
    try {
      integ->Initialize(sys, s);
      ADD_FAILURE() << integ->Name() << ": no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(integ->Name() + ": options.sparse needs the force Jacobian", 0), 0u)
          << what;
      EXPECT_NE(what.find("'spring_without_jacobian'"), std::string::npos) << what;
    }
  }
}

TEST(SundialsInput, BadOptionsAndStatesAreInputErrors) {
  const SecondOrderSystem sys = Sdof(1.0, 0.0);
  State s = MakeState(1, 0.0, 0.01);
  State wrong = MakeState(2, 0.0, 0.01);
  State no_step = MakeState(1, 0.0, 0.0);
  EXPECT_THROW(Cvode(CvodeOptions{.atol = 0.0}).Initialize(sys, s), InputError);
  EXPECT_THROW(Cvode(CvodeOptions{.max_order = 6}).Initialize(sys, s), InputError);
  EXPECT_NO_THROW(Cvode(CvodeOptions{.adams = true, .max_order = 12}).Initialize(sys, s));
  EXPECT_THROW(Ida(IdaOptions{.rtol = -1.0}).Initialize(sys, s), InputError);
  EXPECT_THROW(Ida(IdaOptions{.max_order = 6}).Initialize(sys, s), InputError);
  EXPECT_THROW(Cvode(CvodeOptions{}).Initialize(sys, wrong), InputError);
  EXPECT_THROW(Ida(IdaOptions{}).Initialize(sys, wrong), InputError);
  EXPECT_THROW(Cvode(CvodeOptions{}).Initialize(sys, no_step), InputError);
  EXPECT_THROW(Ida(IdaOptions{}).Initialize(sys, no_step), InputError);
}

// SUNDIALS' own failure goes into the StepFailure (flag name, time, grid step), not
// to stderr.
TEST(SundialsFailures, SolverFailureIsAQuietStepFailure) {
  const SecondOrderSystem sys = Sdof(2.0 * kPi, 0.0);
  std::vector<std::pair<std::unique_ptr<Integrator>, std::string>> solvers;
  solvers.emplace_back(std::make_unique<Cvode>(CvodeOptions{.max_num_steps = 2}),
                       "CV_TOO_MUCH_WORK");
  solvers.emplace_back(std::make_unique<Ida>(IdaOptions{.max_num_steps = 2}), "IDA_TOO_MUCH_WORK");
  for (auto& [integ, flag] : solvers) {
    SCOPED_TRACE(integ->Name());
    State s = MakeState(1, 0.0, 0.5);
    s.q << 0.01;
    integ->Initialize(sys, s);
    ::testing::internal::CaptureStderr();
    try {
      integ->AdvanceTo(s, 4);
      ADD_FAILURE() << "no StepFailure";
    } catch (const StepFailure& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(integ->Name() + " failed at t=", 0), 0u) << what;
      EXPECT_NE(what.find(flag), std::string::npos) << what;
      EXPECT_NE(what.find("grid step 1"), std::string::npos) << what;
      EXPECT_EQ(e.step(), 1);
      EXPECT_GT(e.time(), 0.0);
      EXPECT_LT(e.time(), 0.5);
      EXPECT_EQ(s.n, 0);
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
}

}  // namespace
}  // namespace rq
