// solvers/newmark.cpp: Newmark-beta / HHT-alpha in three algebraic forms.
//
// one step, written once for every form (x is the form's unknown):
//
//   predictor   a_{n+1} = a_n:  q^0 = q_n + h v_n + h^2/2 a_n,  v^0 = v_n + h a_n
//   iterate     linearise f about the iterate (q^k, v^k) = (q, v)(x^k):
//                 f ~ f^k + J_x (x - x^k),  J_x = c_q df/dq + c_v df/dv
//               with (c_q, c_v) = (1, gamma/(beta h)) for the total and incremental
//               forms and (beta h^2, gamma h) for the acceleration form; solve
//                 (A - (1+alpha) J_x) x^{k+1} = (1+alpha) (f^k - J_x x^k) + b_n
//               where A and b_n are the form's textbook effective matrix and load.
//   residual    r = (1+alpha) (f(x^{k+1}) - f^k - J_x (x^{k+1} - x^k))   (n_dof, N)
//               this is the out-of-balance force of the step equation
//                 M a + (1+alpha)(C v + K q) - alpha(C v_n + K q_n)
//                     - (1+alpha) f + alpha f_n = 0
//               at x^{k+1}, exactly up to the round-off of the linear solve; it is
//               computed from force differences because evaluating the equation
//               directly cancels terms of size a0 |q| (a0 = 1/(beta h^2) = 4e16 at
//               h = 1e-8), so it could never fall below a tolerance in N.
//   converge    |r|_inf <= atol + rtol max(|f|_inf, |M a|_inf).
//
// without a Jacobian J_x = 0 and the iteration is modified Newton (a fixed point) on
// the linear effective matrix, factored once. a linear problem converges in one solve,
// which is the textbook step with f_{n+1} = f(t_{n+1}).
//
// forms (alpha = 0 gives the textbook expressions exactly):
//   total         A = a0 M + (1+alpha)(a1 C + K)
//                 b = M (a0 q_n + a2 v_n + a3 a_n)
//                     + (1+alpha) C (a1 q_n + a4 v_n + a5 a_n) + alpha (C v_n + K q_n - f_n)
//                 a = a0 (q - q_n) - a2 v_n - a3 a_n,  v = v_n + h ((1-gamma) a_n + gamma a)
//                 (Bathe §9.2.4: a0 = 1/(beta h^2), a1 = gamma/(beta h), a2 = 1/(beta h),
//                 a3 = 1/(2 beta) - 1, a4 = gamma/beta - 1, a5 = h/2 (gamma/beta - 2))
//   incremental   A as above (Chopra's k^), unknown dq, right-hand side
//                 (1+alpha) df + r_n + M (v_n/(beta h) + a_n/(2 beta))
//                     + (1+alpha) C (gamma/beta v_n + h (gamma/(2 beta) - 1) a_n)
//                 dv = gamma/(beta h) dq - gamma/beta v_n + h (1 - gamma/(2 beta)) a_n
//                 da = dq/(beta h^2) - v_n/(beta h) - a_n/(2 beta)
//                 r_n = f_n - M a_n - C v_n - K q_n is zero for alpha = 0 (Chopra drops
//                 it); HHT leaves r_{n+1} = alpha (C dv + K dq - df), carried to the next
//                 step so that the incremental form solves the same HHT equation.
//   acceleration  A = M + (1+alpha)(gamma h C + beta h^2 K)
//                 q~ = q_n + h v_n + (1/2 - beta) h^2 a_n,  v~ = v_n + (1 - gamma) h a_n
//                 b = -(1+alpha)(C v~ + K q~) + alpha (C v_n + K q_n - f_n)
//                 q = q~ + beta h^2 a,  v = v~ + gamma h a
#include "solvers/newmark.h"

#include "solvers/newmark_algebra.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace rq {

// ---------------------------------------------------------------- options and names

NewmarkForm NewmarkFormFromString(const std::string& name) {
  if (name == "total") return NewmarkForm::kTotal;
  if (name == "incremental") return NewmarkForm::kIncremental;
  if (name == "acceleration") return NewmarkForm::kAcceleration;
  throw InputError("newmark form '" + name +
                   "' is unknown: expected one of total, incremental, acceleration");
}

std::string ToString(NewmarkForm form) {
  switch (form) {
    case NewmarkForm::kTotal:
      return "total";
    case NewmarkForm::kIncremental:
      return "incremental";
    case NewmarkForm::kAcceleration:
      return "acceleration";
  }
  throw InternalError("unknown NewmarkForm value");
}

NewmarkOptions NewmarkOptions::AverageAcceleration() {
  NewmarkOptions o;
  o.beta = 0.25;
  o.gamma = 0.5;
  o.alpha = 0.0;
  return o;
}

NewmarkOptions NewmarkOptions::LinearAcceleration() {
  NewmarkOptions o;
  o.beta = 1.0 / 6.0;
  o.gamma = 0.5;
  o.alpha = 0.0;
  return o;
}

NewmarkOptions NewmarkOptions::HHT(double alpha) {
  NewmarkOptions o;
  o.alpha = alpha;
  o.gamma = 0.5 * (1.0 - 2.0 * alpha);
  o.beta = 0.25 * (1.0 - alpha) * (1.0 - alpha);
  return o;
}

namespace {

[[noreturn]] void BadOption(const char* name, double value, const char* expected) {
  std::ostringstream os;
  os.precision(17);
  os << "newmark option '" << name << "' = " << value << " is out of range: expected " << expected;
  throw InputError(os.str());
}

}  // namespace

void NewmarkOptions::Validate() const {
  if (!(beta > 0.0 && std::isfinite(beta)))
    BadOption("beta", beta, "0 < beta < inf (1/4 average, 1/6 linear acceleration)");
  if (!(gamma >= 0.0 && std::isfinite(gamma)))
    BadOption("gamma", gamma,
              "0 <= gamma < inf (gamma >= 1/2 recommended: below it the "
              "scheme amplifies)");
  if (!(alpha >= -1.0 / 3.0 && alpha <= 0.0))
    BadOption("alpha", alpha, "-1/3 <= alpha <= 0 (HHT sign convention)");
  if (!(force_rtol >= 0.0 && std::isfinite(force_rtol)))
    BadOption("force_rtol", force_rtol, "0 <= force_rtol < inf");
  if (!(force_atol >= 0.0 && std::isfinite(force_atol)))
    BadOption("force_atol", force_atol, "0 <= force_atol < inf (N)");
  if (max_iterations < 1) BadOption("max_iterations", max_iterations, "max_iterations >= 1");
}

// ---------------------------------------------------------------- linear algebra
//
// the step is written once over a vector type Vec: double for n_dof == 1 (the scalar
// fast path, the same algorithm without Eigen's dynamic-size overhead) and Vector with
// sparse matrices otherwise (solvers/newmark_algebra.h: the Newton matrix refilled and
// refactored in place). neither allocates per step, except SparseLU's factorize and solve,
// used only when an effective matrix is not symmetric, and the force terms themselves.

namespace {

inline void Mul(double a, double x, double& out) { out = a * x; }
inline void AddMul(double a, double x, double& out) { out += a * x; }
inline void Mul(const SparseMatrix& a, const Vector& x, Vector& out) { out.noalias() = a * x; }
inline void AddMul(const SparseMatrix& a, const Vector& x, Vector& out) { out.noalias() += a * x; }
inline double NormInf(double x) { return std::abs(x); }
inline double NormInf(const Vector& x) { return x.lpNorm<Eigen::Infinity>(); }
inline void SetZero(double& x) { x = 0.0; }
inline void SetZero(Vector& x) { x.setZero(); }
inline void Load(const Vector& src, double& dst) { dst = src[0]; }
inline void Load(const Vector& src, Vector& dst) { dst = src; }
inline void Store(double& src, Vector& dst) { dst[0] = src; }
// a copy, not a swap: callers may hold state.q.data() (a recorder's Map) across steps.
inline void Store(Vector& src, Vector& dst) { dst = src; }

using detail::CollectJacobian;
using detail::FormMatrix;
using detail::MakeFormMatrix;
using detail::SparseAlgebra;

class ScalarAlgebra {
 public:
  using Vec = double;
  using Mat = double;

  ScalarAlgebra(const SecondOrderSystem& sys, const FormMatrix& fm)
      : sys_(sys), fm_(fm), q1_(Vector::Zero(1)), v1_(Vector::Zero(1)), f1_(Vector::Zero(1)) {
    m_ = sys.mass().coeff(0, 0);
    c_ = sys.damping().coeff(0, 0);
    k_ = sys.stiffness().coeff(0, 0);
    a_lin_ = fm.cm * m_ + fm.cc * c_ + fm.ck * k_;
    a_ = a_lin_;
    tq_.reserve(8);
    tv_.reserve(8);
  }
  bool LinearIsRegular() const { return a_lin_ != 0.0 && std::isfinite(a_lin_); }
  double M() const { return m_; }
  double C() const { return c_; }
  double K() const { return k_; }
  void Resize(double& x) const { x = 0.0; }

  // f = the sum of the terms with the committed history, as SecondOrderSystem::Force,
  // without its setZero (a memset call for a 1-vector).
  void Force(double t, double q, double v, const Vector& history, double& f) {
    q1_[0] = q;
    v1_[0] = v;
    f1_[0] = 0.0;
    sys_.AddForces(t, q1_, v1_, history, f1_);
    f = f1_[0];
  }
  // J_x at (t, q, v); selects the matrix Solve uses. false: singular.
  bool Jacobian(double t, double q, double v, const Vector& history) {
    q1_[0] = q;
    v1_[0] = v;
    CollectJacobian(sys_, t, q1_, v1_, history, tq_, tv_);
    double jq = 0.0, jv = 0.0;
    for (const Triplet& e : tq_) jq += e.value();
    for (const Triplet& e : tv_) jv += e.value();
    jx_ = fm_.cq * jq + fm_.cv * jv;
    if (jx_ != jx_factored_) {
      jx_factored_ = jx_;
      a_ = a_lin_ - fm_.w * jx_;
    }
    return a_ != 0.0 && std::isfinite(a_);
  }
  bool HasJacobian() const { return jx_ != 0.0; }
  void MulJ(double x, double& out) const { out = jx_ * x; }
  // a division, not a stored reciprocal: one rounding, as in the LDLT solve (the
  // total form's round-off, the subject of seed §6.1, is that of this quotient).
  void Solve(double rhs, double& x) const { x = rhs / a_; }

 private:
  const SecondOrderSystem& sys_;
  FormMatrix fm_;
  double m_, c_, k_;
  double a_lin_, a_;  // the effective matrix without J, and the one Solve uses
  double jx_ = 0.0, jx_factored_ = 0.0;
  Vector q1_, v1_, f1_;  // (1) the system's force interface
  Triplets tq_, tv_;
};

}  // namespace

// ---------------------------------------------------------------- the step

namespace detail {
struct StepResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;   // |r|_inf, N
  double tolerance = 0.0;  // N
  const char* why = "";
};

class NewmarkStepper {
 public:
  virtual ~NewmarkStepper() = default;
  // steps until s.n == n_target or a step fails (then s is at the failed step's start).
  virtual StepResult Advance(State& s, int64_t n_target) = 0;
};
}  // namespace detail

namespace {

using detail::StepResult;

template <class LA>
class Stepper final : public detail::NewmarkStepper {
 public:
  using Vec = typename LA::Vec;

  Stepper(const SecondOrderSystem& sys, const NewmarkOptions& o, const State& s,
          IntegratorStats& stats)
      : sys_(sys),
        o_(o),
        stats_(stats),
        h_(s.h),
        w_(1.0 + o.alpha),
        a0_(1.0 / (o.beta * s.h * s.h)),
        a1_(o.gamma / (o.beta * s.h)),
        a2_(1.0 / (o.beta * s.h)),
        a3_(1.0 / (2.0 * o.beta) - 1.0),
        a4_(o.gamma / o.beta - 1.0),
        a5_(0.5 * s.h * (o.gamma / o.beta - 2.0)),
        i_ma_(1.0 / (2.0 * o.beta)),
        i_cv_(o.gamma / o.beta),
        i_ca_(s.h * (o.gamma / (2.0 * o.beta) - 1.0)),
        hh2_(0.5 * s.h * s.h),
        qt_a_((0.5 - o.beta) * s.h * s.h),
        vt_a_((1.0 - o.gamma) * s.h),
        bh2_(o.beta * s.h * s.h),
        gh_(o.gamma * s.h),
        has_terms_(!sys.force_terms().empty()),
        newton_(has_terms_ && sys.HasForceJacobian()),
        need_fn_(o.alpha != 0.0 || o.form == NewmarkForm::kIncremental),
        has_history_(sys.HasHistory()),
        la_(sys, MakeFormMatrix(o, s.h)),
        history_(&s.history) {
    for (Vec* x : {&qn_, &vn_, &an_, &fn_, &rn_, &qt_, &vt_, &dv_, &b_, &x_, &xk_, &q_, &v_, &a_,
                   &fk_, &f_, &rhs_, &tmp_, &jx_})
      la_.Resize(*x);
    if (!la_.LinearIsRegular())
      throw InputError("newmark: the effective matrix of the " + ToString(o.form) +
                       " form is singular for h = " + std::to_string(s.h) + " s (check M, C, K)");
    if (need_fn_) {
      Load(s.q, qn_);
      Load(s.v, vn_);
      Force(s.time(), qn_, vn_, fn_);
      SetZero(rn_);  // Initialize made a_n satisfy the equation of motion
      cached_n_ = s.n;
    }
  }

  StepResult Advance(State& s, int64_t n_target) override {
    RQ_VERIFY(s.h == h_, "newmark: state.h = " << s.h << " s differs from h = " << h_
                                               << " s given to Initialize");
    StepResult r;
    r.converged = true;
    while (s.n < n_target) {
      r = Step(s);
      if (!r.converged) break;
    }
    return r;
  }

 private:
  StepResult Step(State& s) {
    const double t1 = s.TimeAt(s.n + 1);
    const double alpha = o_.alpha, h = h_;
    history_ = &s.history;  // committed at t_n: every trial force of the step reads it
    Load(s.q, qn_);
    Load(s.v, vn_);
    Load(s.a, an_);
    if (need_fn_ && cached_n_ != s.n) RefreshStart(s);

    // b_n, the part of the right-hand side that the iteration does not change, and
    // the predictor x^0 (a_{n+1} = a_n)
    switch (o_.form) {
      case NewmarkForm::kTotal:
        tmp_ = a0_ * qn_ + a2_ * vn_ + a3_ * an_;
        Mul(la_.M(), tmp_, b_);
        tmp_ = w_ * (a1_ * qn_ + a4_ * vn_ + a5_ * an_) + alpha * vn_;
        AddMul(la_.C(), tmp_, b_);
        if (alpha != 0.0) {
          tmp_ = alpha * qn_;
          AddMul(la_.K(), tmp_, b_);
          b_ -= alpha * fn_;
        }
        x_ = qn_ + h * vn_ + hh2_ * an_;
        break;
      case NewmarkForm::kIncremental:
        // M (v_n/(beta h) + a_n/(2 beta)) + (1+alpha) C (gamma/beta v_n
        //   + h (gamma/(2 beta) - 1) a_n)
        tmp_ = a2_ * vn_ + i_ma_ * an_;
        Mul(la_.M(), tmp_, b_);
        tmp_ = w_ * (i_cv_ * vn_ + i_ca_ * an_);
        AddMul(la_.C(), tmp_, b_);
        if (alpha != 0.0) b_ += rn_;
        x_ = h * vn_ + hh2_ * an_;
        break;
      case NewmarkForm::kAcceleration:
        qt_ = qn_ + h * vn_ + qt_a_ * an_;
        vt_ = vn_ + vt_a_ * an_;
        tmp_ = (-w_) * vt_ + alpha * vn_;
        Mul(la_.C(), tmp_, b_);
        tmp_ = (-w_) * qt_ + alpha * qn_;
        AddMul(la_.K(), tmp_, b_);
        if (alpha != 0.0) b_ -= alpha * fn_;
        x_ = an_;
        break;
    }
    Recover();
    Force(t1, q_, v_, f_);

    StepResult res;
    for (int it = 1;; ++it) {
      res.iterations = it;
      std::swap(xk_, x_);
      std::swap(fk_, f_);
      // (q_, v_) is the iterate x^k; linearise about it
      bool jac = false;
      if (newton_) {
        ++stats_.jacobian_evals;
        if (!la_.Jacobian(t1, q_, v_, *history_)) {
          res.why = "the Newton matrix is singular";
          res.residual = std::numeric_limits<double>::infinity();
          break;
        }
        jac = la_.HasJacobian();
      }
      if (jac) {
        la_.MulJ(xk_, jx_);
        tmp_ = fk_ - jx_;  // f^k - J_x x^k
      } else {
        tmp_ = fk_;
      }
      if (o_.form == NewmarkForm::kIncremental)
        rhs_ = w_ * (tmp_ - fn_) + b_;  // (1+alpha) df + ...
      else
        rhs_ = w_ * tmp_ + b_;
      la_.Solve(rhs_, x_);
      Recover();
      Force(t1, q_, v_, f_);

      // out-of-balance force of the step equation at x^{k+1}
      if (jac) {
        tmp_ = x_ - xk_;
        la_.MulJ(tmp_, jx_);
        tmp_ = w_ * (f_ - fk_ - jx_);
      } else {
        tmp_ = w_ * (f_ - fk_);
      }
      res.residual = NormInf(tmp_);
      res.tolerance = o_.force_atol + o_.force_rtol * NormInf(f_);
      if (!(res.residual <= res.tolerance)) {
        Mul(la_.M(), a_, tmp_);
        res.tolerance = std::max(res.tolerance, o_.force_atol + o_.force_rtol * NormInf(tmp_));
      }
      if (res.residual <= res.tolerance) {
        res.converged = true;
        break;
      }
      if (it >= o_.max_iterations || !std::isfinite(res.residual)) {
        res.why = "the iteration did not converge";
        break;
      }
    }
    stats_.iterations += res.iterations;
    if (!res.converged) return res;

    // accept
    if (need_fn_) {
      if (alpha != 0.0 && o_.form == NewmarkForm::kIncremental) {
        // r_{n+1} = alpha (C dv + K dq - df)
        rn_ = (-alpha) * (f_ - fn_);
        tmp_ = alpha * dv_;
        AddMul(la_.C(), tmp_, rn_);
        tmp_ = alpha * x_;
        AddMul(la_.K(), tmp_, rn_);
      }
      std::swap(fn_, f_);
      cached_n_ = s.n + 1;
    }
    Store(q_, s.q);
    Store(v_, s.v);
    Store(a_, s.a);
    if (has_history_) {
      // the accepted step commits the history at its end; f_n of the next step is
      // re-evaluated with it
      sys_.CommitHistory(t1, s.q, s.v, s.history);
      if (need_fn_) Force(t1, q_, v_, fn_);
    }
    ++s.n;
    ++stats_.steps;
    stats_.max_iterations_in_step = std::max(stats_.max_iterations_in_step, res.iterations);
    stats_.max_residual = std::max(stats_.max_residual, res.residual);
    return res;
  }

  void Force(double t, const Vec& q, const Vec& v, Vec& f) {
    if (!has_terms_) {
      SetZero(f);
      return;
    }
    ++stats_.force_evals;
    la_.Force(t, q, v, *history_, f);
  }

  // f_n and r_n for a state this stepper did not produce.
  void RefreshStart(const State& s) {
    Force(s.time(), qn_, vn_, fn_);
    SetZero(rn_);
    if (o_.alpha != 0.0 && o_.form == NewmarkForm::kIncremental) {
      // r_n = f_n - M a_n - C v_n - K q_n
      rn_ = fn_;
      tmp_ = -an_;
      AddMul(la_.M(), tmp_, rn_);
      tmp_ = -vn_;
      AddMul(la_.C(), tmp_, rn_);
      tmp_ = -qn_;
      AddMul(la_.K(), tmp_, rn_);
    }
    cached_n_ = s.n;
  }

  // (q_, v_, a_) from the form's unknown x_, by the form's own update formulas.
  void Recover() {
    switch (o_.form) {
      case NewmarkForm::kTotal:
        a_ = a0_ * (x_ - qn_) - a2_ * vn_ - a3_ * an_;
        v_ = vn_ + h_ * (one_m_gamma_ * an_ + o_.gamma * a_);
        q_ = x_;
        break;
      case NewmarkForm::kIncremental:
        // dv = gamma/(beta h) dq - gamma/beta v_n + h (1 - gamma/(2 beta)) a_n
        // da = dq/(beta h^2) - v_n/(beta h) - a_n/(2 beta)
        dv_ = a1_ * x_ - i_cv_ * vn_ - i_ca_ * an_;
        a_ = an_ + (a0_ * x_ - a2_ * vn_ - i_ma_ * an_);
        q_ = qn_ + x_;
        v_ = vn_ + dv_;
        break;
      case NewmarkForm::kAcceleration:
        a_ = x_;
        q_ = qt_ + bh2_ * x_;
        v_ = vt_ + gh_ * x_;
        break;
    }
  }

  const SecondOrderSystem& sys_;
  const NewmarkOptions o_;
  IntegratorStats& stats_;
  // scheme coefficients: Bathe's a0..a5; Chopra's incremental 1/(2 beta), gamma/beta,
  // h (gamma/(2 beta) - 1); predictors h^2/2, (1/2 - beta) h^2, (1 - gamma) h; and
  // beta h^2, gamma h of the acceleration form
  const double h_, w_, a0_, a1_, a2_, a3_, a4_, a5_, i_ma_, i_cv_, i_ca_, hh2_, qt_a_, vt_a_, bh2_,
      gh_, one_m_gamma_ = 1.0 - o_.gamma;
  const bool has_terms_, newton_, need_fn_, has_history_;
  LA la_;
  const Vector* history_;  // the state's history, committed at the start of the step
  int64_t cached_n_ = -1;  // step at which fn_, rn_ hold f_n, r_n
  // (n_dof) workspace: start of step, HHT/incremental memory, predictors, iterates
  Vec qn_, vn_, an_, fn_, rn_, qt_, vt_, dv_, b_, x_, xk_, q_, v_, a_, fk_, f_, rhs_, tmp_, jx_;
};

}  // namespace

// ---------------------------------------------------------------- Newmark

Newmark::Newmark(NewmarkOptions options) : options_(options) { options_.Validate(); }

Newmark::~Newmark() = default;

void Newmark::Initialize(const SecondOrderSystem& sys, State& state) {
  const int n = sys.size();
  if (!(state.h > 0.0 && std::isfinite(state.h))) {
    std::ostringstream os;
    os << "newmark: state.h = " << state.h << " s is out of range: expected 0 < h < inf";
    throw InputError(os.str());
  }
  RQ_VERIFY(state.q.size() == n && state.v.size() == n,
            "newmark: state has q (" << state.q.size() << "), v (" << state.v.size()
                                     << "), the system " << n << " dof");
  stats_ = IntegratorStats();
  impl_.reset();
  InitializeHistory(sys, state);
  state.a = sys.Acceleration(state.time(), state.q, state.v, state.history);
  if (!sys.force_terms().empty()) ++stats_.force_evals;
  if (n == 1)
    impl_ = std::make_unique<Stepper<ScalarAlgebra>>(sys, options_, state, stats_);
  else
    impl_ = std::make_unique<Stepper<SparseAlgebra>>(sys, options_, state, stats_);
  sys_ = &sys;
  last_.Record(state);
}

void Newmark::Step(State& state) { AdvanceTo(state, state.n + 1); }

void Newmark::AdvanceTo(State& state, int64_t n_target) {
  RQ_VERIFY(impl_ != nullptr, "newmark: AdvanceTo before Initialize");
  RQ_VERIFY(n_target >= state.n, "newmark: AdvanceTo(" << n_target << ") from step " << state.n);
  if (!last_.Matches(state)) {
    // changed outside: start afresh from it, the counters continuing
    const IntegratorStats before = stats_;
    Initialize(*sys_, state);
    stats_.steps += before.steps;
    stats_.iterations += before.iterations;
    stats_.force_evals += before.force_evals;
    stats_.jacobian_evals += before.jacobian_evals;
    stats_.events += before.events;
    stats_.rejected += before.rejected;
    stats_.max_iterations_in_step =
        std::max(stats_.max_iterations_in_step, before.max_iterations_in_step);
    stats_.max_residual = std::max(stats_.max_residual, before.max_residual);
  }
  StepResult r;
  try {
    r = impl_->Advance(state, n_target);
  } catch (...) {  // a force term's exception: the state is at the failed step's start
    last_.Record(state);
    throw;
  }
  last_.Record(state);
  if (r.converged) return;
  const long long step = static_cast<long long>(state.n) + 1;
  const double t = state.TimeAt(state.n + 1);
  std::ostringstream os;
  os.precision(10);
  os << "newmark (" << ToString(options_.form) << "): step " << step << " to t = " << t
     << " s failed after " << r.iterations << " iteration(s): " << r.why
     << "; out-of-balance force " << r.residual << " N, tolerance " << r.tolerance
     << " N. the state is left at step " << state.n << " (t = " << state.time() << " s)";
  throw StepFailure(os.str(), t, step);
}

}  // namespace rq
