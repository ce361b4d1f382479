#include "solvers/exact_modal.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

namespace rq {
namespace {

// solves V a = y for the (m+1) x (m+1) Vandermonde V_jk = theta_j^k, column by column.
void InvertVandermonde(const std::vector<double>& theta, double inv[4][4]) {
  const int n = static_cast<int>(theta.size());
  long double a[4][8] = {};
  for (int j = 0; j < n; ++j) {
    long double p = 1;
    for (int k = 0; k < n; ++k, p *= theta[j]) a[j][k] = p;
    a[j][n + j] = 1;
  }
  for (int col = 0; col < n; ++col) {  // Gauss-Jordan with partial pivoting
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[piv][col])) piv = r;
    for (int c = 0; c < 2 * n; ++c) std::swap(a[col][c], a[piv][c]);
    const long double d = a[col][col];
    for (int c = 0; c < 2 * n; ++c) a[col][c] /= d;
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const long double f = a[r][col];
      for (int c = 0; c < 2 * n; ++c) a[r][c] -= f * a[col][c];
    }
  }
  // a[k][n + j]: coefficient k from node value j
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) inv[k][j] = static_cast<double>(a[k][n + j]);
}

}  // namespace

void ExactModalOptions::Validate() const {
  if (degree < 0 || degree > ModalTransfer::kMaxDegree) {
    std::ostringstream os;
    os << "degree: expected 0, 1, 2 or 3, got " << degree;
    throw InputError(os.str());
  }
  if (!(force_rtol >= 0) || !(force_atol >= 0))
    throw InputError("force_rtol, force_atol: expected numbers >= 0");
  if (max_iterations < 1) throw InputError("max_iterations: expected an integer >= 1");
  if (max_subdivisions < 0 || max_subdivisions > 40)
    throw InputError("max_subdivisions: expected an integer from 0 to 40");
  if (subdivide_after < 1) throw InputError("subdivide_after: expected an integer >= 1");
  if (aitken_after < 0) throw InputError("aitken_after: expected an integer >= 0");
}

std::vector<double> ExactModal::Nodes(int degree) {
  switch (degree) {
    case 0: return {0.0};
    case 1: return {0.0, 1.0};
    case 2: return {0.0, 0.5, 1.0};
    case 3: {
      const double r5 = std::sqrt(5.0);
      return {0.0, (5.0 - r5) / 10.0, (5.0 + r5) / 10.0, 1.0};
    }
    default: throw InputError("degree: expected 0, 1, 2 or 3");
  }
}

ExactModal::ExactModal(ExactModalOptions options) : opt_(options) {
  opt_.Validate();
  m_ = opt_.degree;
  theta_ = Nodes(m_);
  nodes_ = m_ + 1;
  InvertVandermonde(theta_, vinv_);
  // extrap_[j][l]: previous polynomial evaluated at 1 + theta_j from its nodal values
  for (int j = 0; j < nodes_; ++j)
    for (int l = 0; l < nodes_; ++l) {
      double s = 0, p = 1;
      for (int k = 0; k < nodes_; ++k, p *= 1.0 + theta_[j]) s += p * vinv_[k][l];
      extrap_[j][l] = s;
    }
}

void ExactModal::BuildPlan(double length, Plan& plan) const {
  // points where the state is needed: nodes 1..m, or the step end for m = 0
  const int points = std::max(m_, 1);
  plan.length = length;
  plan.weights.resize(static_cast<size_t>(points) * n_);
  for (int j = 0; j < points; ++j) {
    const double th = (m_ == 0) ? 1.0 : theta_[j + 1];
    for (int i = 0; i < n_; ++i) {
      const ModalTransfer t = ComputeModalTransfer(c_diag_[i], k_diag_[i], th * length);
      NodeWeights& w = plan.weights[static_cast<size_t>(j) * n_ + i];
      w.ezz = t.ezz;
      w.ezv = t.ezv;
      w.evz = t.evz;
      w.evv = t.evv;
      for (int l = 0; l < kMaxNodes; ++l) {
        w.wz[l] = 0;
        w.wv[l] = 0;
      }
      // p(theta_j L s') in the sub-step basis has coefficients a_k theta_j^k
      for (int l = 0; l < nodes_; ++l) {
        double sz = 0, sv = 0, p = 1;
        for (int k = 0; k < nodes_; ++k, p *= th) {
          sz += t.gz[k] * p * vinv_[k][l];
          sv += t.gv[k] * p * vinv_[k][l];
        }
        w.wz[l] = sz;
        w.wv[l] = sv;
      }
    }
  }
}

void ExactModal::Initialize(const SecondOrderSystem& sys, State& state) {
  if (!sys.is_modal())
    throw InputError(
        "integrator.method: the exact integrator needs a modal system (M = I, "
        "K = diag omega^2); reduce the model to its modes first");
  if (!(state.h > 0) || !std::isfinite(state.h)) {
    std::ostringstream os;
    os << opt_.dt_key << ": expected a step > 0, got " << state.h;
    throw InputError(os.str());
  }
  sys_ = &sys;
  n_ = sys.size();
  RQ_VERIFY(state.q.size() == n_ && state.v.size() == n_,
            "state has " << state.q.size() << " dofs, system " << n_);
  InitializeHistory(sys, state);
  history_ = &state.history;
  has_history_ = sys.HasHistory();
  c_diag_ = Vector(sys.damping().diagonal());
  k_diag_ = sys.omega_squared();
  for (int i = 0; i < n_; ++i) {
    const double omega = std::sqrt(std::max(k_diag_[i], 0.0));
    const double rho = state.h * (std::fabs(c_diag_[i]) + omega);
    if (!(rho <= opt_.max_step_rho)) {
      std::ostringstream os;
      os << opt_.dt_key << ": a step of " << state.h << " s is too long for mode " << i + 1 << " of " << n_
         << " (omega = " << omega << " rad/s): h (|c| + omega) = " << rho << " is beyond "
         << opt_.max_step_rho << ", the most one step of the exact modal transfer crosses; a smaller "
         << "dt_s, or fewer modes";
      throw InputError(os.str());
    }
  }
  c_off_ = sys.damping();
  for (int k = 0; k < c_off_.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(c_off_, k); it; ++it)
      if (it.row() == it.col()) it.valueRef() = 0.0;
  c_off_.prune(0.0);
  has_off_ = c_off_.nonZeros() > 0;

  for (int j = 0; j < kMaxNodes; ++j) {
    zn_[j] = Vector::Zero(n_);
    vn_[j] = Vector::Zero(n_);
  }
  for (auto& b : bank_) b.assign(static_cast<size_t>(kMaxNodes) * n_, 0.0);
  p_new_.assign(static_cast<size_t>(kMaxNodes) * n_, 0.0);
  r_prev_.assign(static_cast<size_t>(kMaxNodes) * n_, 0.0);
  save_q_ = Vector::Zero(n_);
  save_v_ = Vector::Zero(n_);
  save_qlo_ = Vector::Zero(n_);
  save_vlo_ = Vector::Zero(n_);
  save_hist_ = Vector::Zero(sys.HistorySize());
  level_ = 0;
  cur_ = 0;
  f_buf_ = Vector::Zero(n_);
  events_ = opt_.locate_events && sys.NumSwitches() > 0;
  scalar_ = sys.HasScalarForm();
  s_end_ = Vector::Zero(sys.NumSwitches());
  whole_fast_ = opt_.max_subdivisions > 0 || opt_.aitken_after == 0;
  q_trial_ = Vector::Zero(n_);
  v_trial_ = Vector::Zero(n_);
  yq_ = Vector::Zero(n_);
  yv_ = Vector::Zero(n_);
  if (state.q_lo.size() != n_) state.q_lo = Vector::Zero(n_);
  if (state.v_lo.size() != n_) state.v_lo = Vector::Zero(n_);
  BuildPlan(state.h, main_plan_);

  zn_[0] = state.q;
  vn_[0] = state.v;
  p0_pending_ = true;
  p0_time_ = state.time();
  EnsureStartForce(state.n);  // StepFailure when f is not finite there
  has_prev_ = false;
  sign_.assign(sys.NumSwitches(), 0);
  if (sys.NumSwitches() > 0) {
    sys.Switches(state.time(), state.q, state.v, state.history, s_start_);
    for (int i = 0; i < s_start_.size(); ++i) sign_[i] = (s_start_[i] > 0) - (s_start_[i] < 0);
  }
  SetAcceleration(state);
  last_.Record(state);
}

void ExactModal::EnsureStartForce(int64_t step) {
  if (!p0_pending_) return;
  double* p0 = P(0);
  EvalNodeForce(p0_time_, 0, p0);
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(p0[i])) ThrowStartForce(i, p0[i], p0_time_, step);
  p0_pending_ = false;
}

void ExactModal::ThrowStartForce(int i, double p, double t, int64_t step) {
  std::ostringstream os;
  os.precision(10);
  os << "exact integrator: the force p_" << i << " = " << p << " N at t = " << t
     << " s is not finite";
  throw StepFailure(os.str(), t, step);
}

void ExactModal::SetAcceleration(State& state) const {
  // P(0) is p at the current state, -C_off v included
  state.a.resize(n_);
  const double* p0 = bank_[cur_].data();
  for (int i = 0; i < n_; ++i) state.a[i] = p0[i] - c_diag_[i] * state.v[i] - k_diag_[i] * state.q[i];
}

void ExactModal::NodeForce(double t, int node, double* out) {
  sys_->Force(t, zn_[node], vn_[node], *history_, f_buf_);
  if (has_off_) f_buf_.noalias() -= c_off_ * vn_[node];
  CopyForces(f_buf_.data(), out);
}

int ExactModal::SolveStep(const Plan& plan, double t_begin, const State& state, bool predict,
                          int budget) {
  switch (nodes_) {  // the node count as a constant, so the small loops unroll
    case 1: return 0;  // m = 0, explicit: p = P(0) over the step
    case 2: return SolveStepN<2>(plan, t_begin, state, predict, budget);
    case 3: return SolveStepN<3>(plan, t_begin, state, predict, budget);
    default: return SolveStepN<4>(plan, t_begin, state, predict, budget);
  }
}

void ExactModal::SolvePiece(double t_begin, const State& state, bool full, double& length,
                            const Plan*& plan) {
  for (;;) {
    const bool can_halve = level_ < opt_.max_subdivisions;
    const int budget = can_halve ? std::min(opt_.subdivide_after, opt_.max_iterations)
                                 : opt_.max_iterations;
    try {
      SolveStep(*plan, t_begin, state, full, budget);
      return;
    } catch (const StepFailure&) {
      if (!can_halve) throw;
    }
    // halve the piece and try again from the same start
    ++level_;
    ++stats_.rejected;
    length *= 0.5;
    full = false;
    BuildPlan(length, piece_plan_);
    plan = &piece_plan_;
  }
}

// the closed-form increment of mode i over a (sub)step (modal_transfer.h eq. 2).
template <int N>
inline void ExactModal::Increment(const NodeWeights& w, double q0, double v0,
                                  const double* const* p, int i, double& dz, double& dv) {
  dz = w.ezz * q0 + w.ezv * v0;
  dv = w.evz * q0 + w.evv * v0;
  for (int l = 0; l < N; ++l) {
    dz += w.wz[l] * p[l][i];
    dv += w.wv[l] * p[l][i];
  }
}

template <int N>
inline void ExactModal::GuessN(bool extrapolate) {
  if (extrapolate) {
    const double* pp[N];
    for (int l = 0; l < N; ++l) pp[l] = Pprev(l);
    for (int j = 1; j < N; ++j) {
      double* pj = P(j);
      for (int i = 0; i < n_; ++i) {
        double sum = 0;
        for (int l = 0; l < N; ++l) sum += extrap_[j][l] * pp[l][i];
        pj[i] = sum;
      }
    }
  } else {
    for (int j = 1; j < N; ++j) CopyForces(P(0), P(j));
  }
}

template <int N>
inline void ExactModal::NodalPassN(const Plan& plan, double t_begin, const double* q0,
                                   const double* v0, const double* const* p, int64_t& evals) {
  // nodal states from the current nodal forces (all of them before any is updated)
  for (int j = 1; j < N; ++j) {
    const NodeWeights* w = &plan.weights[static_cast<size_t>(j - 1) * n_];
    double* zq = zn_[j].data();
    double* zv = vn_[j].data();
    for (int i = 0; i < n_; ++i) {
      double dz, dv;
      Increment<N>(w[i], q0[i], v0[i], p, i, dz, dv);
      zq[i] = q0[i] + dz;
      zv[i] = v0[i] + dv;
    }
    NodeForce(t_begin + theta_[j] * plan.length, j, p_new_.data() + static_cast<size_t>(j) * n_);
    ++evals;
  }
}

template <int N>
inline ExactModal::FixedPoint ExactModal::PlainIterationsN(const Plan& plan, double t_begin,
                                                          const double* q0, const double* v0,
                                                          int first, int last, int64_t& evals) {
  FixedPoint fp;
  double* p[N];
  for (int l = 0; l < N; ++l) p[l] = P(l);
  for (int it = first; it <= last; ++it) {
    NodalPassN<N>(plan, t_begin, q0, v0, p, evals);
    double r = 0, scale = 0;
    // 0 while every new nodal force is finite, NaN otherwise (std::max drops a NaN)
    double not_finite = 0;
    for (int i = 0; i < n_; ++i) scale = std::max(scale, std::fabs(p[0][i]));
    for (int j = 1; j < N; ++j) {
      const double* pn = p_new_.data() + static_cast<size_t>(j) * n_;
      double* po = p[j];
      for (int i = 0; i < n_; ++i) {
        r = std::max(r, std::fabs(pn[i] - po[i]));
        scale = std::max(scale, std::fabs(pn[i]));
        not_finite += pn[i] - pn[i];
        po[i] = pn[i];
      }
    }
    fp.it = it;
    fp.scale = scale;
    fp.not_finite = not_finite != 0;
    fp.r = fp.not_finite ? std::numeric_limits<double>::infinity() : r;
    if (fp.not_finite) return fp;
    fp.converged = r <= opt_.force_atol + opt_.force_rtol * scale;
    if (fp.converged || !std::isfinite(r)) return fp;
  }
  return fp;
}

template <int N>
int ExactModal::SolveStepN(const Plan& plan, double t_begin, const State& state, bool predict,
                           int budget) {
  GuessN<N>(predict && has_prev_);
  const double* q0 = state.q.data();
  const double* v0 = state.v.data();
  // after each iteration: true when converged; a StepFailure at the budget or when a
  // force is not finite (r infinite)
  auto done = [&](int it, double r, double scale) {
    if (r <= opt_.force_atol + opt_.force_rtol * scale) {
      stats_.iterations += it;
      stats_.max_iterations_in_step = std::max(stats_.max_iterations_in_step, it);
      stats_.max_residual = std::max(stats_.max_residual, r);
      return true;
    }
    if (it == budget || !std::isfinite(r)) {
      stats_.iterations += it;
      std::ostringstream os;
      os.precision(6);
      os << "exact integrator: the unbalanced force did not converge at t = " << t_begin
         << " s (grid step " << state.n << ", piece of " << plan.length << " s after "
         << level_ << " halvings): |dP| = " << r << " N after " << it
         << " iterations, tolerance " << opt_.force_atol + opt_.force_rtol * scale << " N";
      throw StepFailure(os.str(), t_begin, state.n);
    }
    return false;
  };
  // relaxation is the last resort, at the finest level: above it a step that does not
  // converge is halved (the plain iteration converges when the piece resolves the
  // contact's own period, omega_c L < ~2.4; Aitken would converge on pieces that do not).
  // the plain fixed point up to iteration aitken_after - 1, relaxed from aitken_after on
  const bool can_relax = opt_.aitken_after > 0 && level_ >= opt_.max_subdivisions;
  const int plain_last = can_relax ? std::min(budget, opt_.aitken_after - 1) : budget;
  const FixedPoint fp =
      PlainIterationsN<N>(plan, t_begin, q0, v0, 1, plain_last, stats_.force_evals);
  if (fp.it > 0 && done(fp.it, fp.r, fp.scale)) return fp.it;
  double omega = 1.0;          // Aitken's factor
  bool have_r_prev = false;
  double* p[N];
  for (int l = 0; l < N; ++l) p[l] = P(l);
  for (int it = plain_last + 1; it <= budget; ++it) {
    NodalPassN<N>(plan, t_begin, q0, v0, p, stats_.force_evals);
    double r = 0, scale = 0;
    double not_finite = 0;  // as in PlainIterationsN
    for (int i = 0; i < n_; ++i) scale = std::max(scale, std::fabs(p[0][i]));
    // Aitken: r_k = G(P_k) - P_k; w from r_k and r_{k-1}; P <- P + w r_k
    double num = 0, den = 0;
    for (int j = 1; j < N; ++j) {
      const double* pn = p_new_.data() + static_cast<size_t>(j) * n_;
      const double* po = p[j];
      const double* rp = r_prev_.data() + static_cast<size_t>(j) * n_;
      for (int i = 0; i < n_; ++i) {
        const double rk = pn[i] - po[i];
        r = std::max(r, std::fabs(rk));
        scale = std::max(scale, std::fabs(pn[i]));
        not_finite += rk - rk;  // the old iterate too: a NaN there would vanish from r
        const double d = rk - rp[i];
        num += rp[i] * d;
        den += d * d;
      }
    }
    // num and den overflow (to inf / inf = NaN) for forces beyond ~1e154 N: the factor is
    // then kept (std::clamp passes a NaN through, and a NaN factor would make every later
    // iterate NaN, which the force terms' sign tests can read as "no contact")
    if (have_r_prev && den > 0.0) {
      const double w = -omega * num / den;
      if (std::isfinite(w)) omega = std::clamp(w, 0.02, 2.0);
    }
    const bool converged = r <= opt_.force_atol + opt_.force_rtol * scale;
    for (int j = 1; j < N; ++j) {
      const double* pn = p_new_.data() + static_cast<size_t>(j) * n_;
      double* po = p[j];
      double* rp = r_prev_.data() + static_cast<size_t>(j) * n_;
      for (int i = 0; i < n_; ++i) {
        const double rk = pn[i] - po[i];
        rp[i] = rk;
        po[i] = converged ? pn[i] : po[i] + omega * rk;
      }
    }
    have_r_prev = true;
    if (not_finite != 0) r = std::numeric_limits<double>::infinity();  // a force is not finite
    if (done(it, r, scale)) return it;
  }
  return 0;  // unreachable
}

void ExactModal::EndState(const Plan& plan, const State& state, Vector& q, Vector& v) {
  // from the converged nodal forces: recomputing the end state with them (rather than
  // keeping the iterate's, computed from the forces before the last update) makes the
  // iteration's error second order in the tolerance; measured: 10x smaller at m = 3
  switch (nodes_) {
    case 1: return EndStateN<1>(plan, state, q, v);
    case 2: return EndStateN<2>(plan, state, q, v);
    case 3: return EndStateN<3>(plan, state, q, v);
    default: return EndStateN<4>(plan, state, q, v);
  }
}

template <int N>
void ExactModal::EndStateN(const Plan& plan, const State& state, Vector& q, Vector& v) {
  const int last = std::max(m_, 1) - 1;
  const NodeWeights* w = &plan.weights[static_cast<size_t>(last) * n_];
  const double* p[N];
  for (int l = 0; l < N; ++l) p[l] = P(l);
  const double* q0 = state.q.data();
  const double* v0 = state.v.data();
  const double* qlo = state.q_lo.data();
  const double* vlo = state.v_lo.data();
  const bool comp = opt_.compensated;
  for (int i = 0; i < n_; ++i) {
    double dz, dv;
    Increment<N>(w[i], q0[i], v0[i], p, i, dz, dv);
    // compensated: y = increment + carried low part; Commit keeps what y loses in q + y
    const double yq = comp ? dz + qlo[i] : dz;
    const double yv = comp ? dv + vlo[i] : dv;
    yq_[i] = yq;
    yv_[i] = yv;
    q[i] = q0[i] + yq;
    v[i] = v0[i] + yv;
  }
}

void ExactModal::SaveGridStart(const State& state) {
  save_q_ = state.q;
  save_v_ = state.v;
  save_qlo_ = state.q_lo;
  save_vlo_ = state.v_lo;
  save_hist_ = state.history;
  saved_ = true;
}

void ExactModal::RestoreGridStart(State& state) {
  state.q = save_q_;
  state.v = save_v_;
  state.q_lo = save_qlo_;
  state.v_lo = save_vlo_;
  state.history = save_hist_;
}

void ExactModal::Step(State& state) { Steps(state, state.n + 1); }

void ExactModal::Steps(State& state, int64_t n_target) {
  while (state.n < n_target) {
    // a step that fails leaves the state at its grid start (pieces may have been committed)
    saved_ = false;
    // the halvings of the last step, less one: an impact that needed them keeps most of
    // them, and the step grows back once the iteration converges again
    level_ = std::max(0, level_ - 1);
    if (level_ == 0 && whole_fast_) {
      // the common steps, taken whole, up to the first that needs StepPieces (a whole
      // step leaves level_ at 0 and saved_ false, as Step would set them)
      if (n_ == 1)
        WholeSteps1(state, n_target);
      else
        while (state.n < n_target && TryWholeStep(state)) {
        }
      if (state.n == n_target) return;
    }
    try {
      StepPieces(state);
    } catch (...) {  // StepFailure, or a force term's own exception
      if (saved_) RestoreGridStart(state);
      last_.Invalidate();  // the next AdvanceTo starts afresh from the restored state
      throw;
    }
  }
}

bool ExactModal::TryWholeStep(State& state) {
  switch (nodes_) {
    case 1: return TryWholeStepN<1>(state);
    case 2: return TryWholeStepN<2>(state);
    case 3: return TryWholeStepN<3>(state);
    default: return TryWholeStepN<4>(state);
  }
}

template <int N>
bool ExactModal::TryWholeStepN(State& state) {
  // SolvePiece(full) + SolveStepN<N>(main_plan_, predict) + EndStateN<N> + the switch
  // test + Commit of StepPieces, in the same order of operations (the same bits)
  const Plan& plan = main_plan_;
  const double t_begin = state.time();
  EnsureStartForce(state.n);  // the force at the step's start, when the last commit left it pending
  int it = 0;
  double r = 0;
  int64_t evals = 0;
  if constexpr (N > 1) {
    GuessN<N>(has_prev_);
    const FixedPoint fp = PlainIterationsN<N>(plan, t_begin, state.q.data(), state.v.data(), 1,
                                              WholeStepBudget(), evals);
    // a force not finite: StepPieces fails the step; over the budget: it halves it
    if (!fp.converged) return false;
    it = fp.it;
    r = fp.r;
  }
  EndStateN<N>(plan, state, q_trial_, v_trial_);
  if (events_) {
    sys_->Switches(t_begin + plan.length, q_trial_, v_trial_, state.history, s_end_);
    for (int i = 0; i < s_end_.size(); ++i)
      if (sign_[i] != 0 && s_end_[i] * sign_[i] < 0) return false;  // an event
  }
  if constexpr (N > 1) {
    stats_.iterations += it;
    stats_.max_iterations_in_step = std::max(stats_.max_iterations_in_step, it);
    stats_.max_residual = std::max(stats_.max_residual, r);
    stats_.force_evals += evals;
  }
  Commit(state, t_begin + plan.length);
  if (events_ && has_history_)
    sys_->Switches(t_begin + plan.length, state.q, state.v, state.history, s_end_);
  if (events_)
    for (int i = 0; i < s_end_.size(); ++i)
      if (s_end_[i] != 0) sign_[i] = (s_end_[i] > 0) - (s_end_[i] < 0);
  ++state.n;
  ++stats_.steps;
  has_prev_ = true;
  return true;
}

void ExactModal::WholeSteps1(State& state, int64_t n_target) {
  // the node count and the form as constants (the form's test out of the hot loop)
  switch (nodes_ * 2 + scalar_) {
    case 2: return WholeSteps1N<1, false>(state, n_target);
    case 3: return WholeSteps1N<1, true>(state, n_target);
    case 4: return WholeSteps1N<2, false>(state, n_target);
    case 5: return WholeSteps1N<2, true>(state, n_target);
    case 6: return WholeSteps1N<3, false>(state, n_target);
    case 7: return WholeSteps1N<3, true>(state, n_target);
    case 8: return WholeSteps1N<4, false>(state, n_target);
    default: return WholeSteps1N<4, true>(state, n_target);
  }
}

template <int N, bool kScalar>
void ExactModal::WholeSteps1N(State& state, int64_t n_target) {
  // TryWholeStepN for one mode, step after step: the same operations on scalars, with the
  // state, the nodal forces and the statistics in locals (written back on every exit),
  // the force and the switches through the one-dof form (ForceTerm::AddForce1) where
  // every term has it, else through the Vector calls with the nodal state in zn_, vn_
  const Plan& plan = main_plan_;
  const NodeWeights* w = plan.weights.data();  // node j at w[j - 1]
  const NodeWeights& we = w[std::max(m_, 1) - 1];
  const double* theta = theta_.data();
  const double length = plan.length, t0 = state.t0, h = state.h;
  const int budget = WholeStepBudget();
  const double atol = opt_.force_atol, rtol = opt_.force_rtol;
  const bool comp = opt_.compensated, events = events_, history = has_history_;
  const bool p0_each_step = m_ == 0 || has_history_;
  const int n_switches = events ? static_cast<int>(s_end_.size()) : 0;
  double* s = s_end_.data();
  int* sign = sign_.data();
  const double* hist = state.history.data();
  auto force = [&](double t, double z, double zv) {
    double out = 0.0;  // NodeForce writes it (g++ cannot see it in a unity build)
    if constexpr (kScalar) {
      out = sys_->Force1(t, z, zv, hist);
    } else {
      zn_[1][0] = z;
      vn_[1][0] = zv;
      NodeForce(t, 1, &out);
    }
    return out;
  };
  auto switches = [&](double t, double z, double zv) {
    if constexpr (kScalar) {
      sys_->Switches1(t, z, zv, hist, s);
    } else {
      q_trial_[0] = z;
      v_trial_[0] = zv;
      sys_->Switches(t, q_trial_, v_trial_, state.history, s_end_);
    }
  };

  double q = state.q[0], v = state.v[0], qlo = state.q_lo[0], vlo = state.v_lo[0];
  int64_t n = state.n;
  double p[N], prev[N];  // P(l) of this step and of the previous one
  p[0] = bank_[cur_][0];
  for (int l = 0; l < N; ++l) prev[l] = bank_[cur_ ^ 1][l];
  bool pending = p0_pending_, has_prev = has_prev_;
  double p0_time = p0_time_;
  IntegratorStats st = stats_;
  // the whole steps; the loop ends at n_target or before a step that needs StepPieces,
  // which is then taken from its start (only P(0) may have changed: its evaluation)
  std::exception_ptr failure;  // a force term's exception: the state of the last step taken
  try {
    while (n < n_target) {
      const double t_begin = t0 + static_cast<double>(n) * h;  // state.time()
      if (pending) {  // EnsureStartForce
        p[0] = force(p0_time, q, v);
        ++st.force_evals;
        if (!std::isfinite(p[0])) ThrowStartForce(0, p[0], p0_time, n);
        pending = false;
      }
      int it = 0;
      double r = 0;
      if constexpr (N > 1) {
        if (has_prev) {
          for (int j = 1; j < N; ++j) {
            double sum = 0;
            for (int l = 0; l < N; ++l) sum += extrap_[j][l] * prev[l];
            p[j] = sum;
          }
        } else {
          for (int j = 1; j < N; ++j) p[j] = p[0];
        }
        bool converged = false;
        for (it = 1;; ++it) {
          double pn[N];
          for (int j = 1; j < N; ++j) {
            const NodeWeights& wj = w[j - 1];
            double dz = wj.ezz * q + wj.ezv * v;
            double dv = wj.evz * q + wj.evv * v;
            for (int l = 0; l < N; ++l) {
              dz += wj.wz[l] * p[l];
              dv += wj.wv[l] * p[l];
            }
            pn[j] = force(t_begin + theta[j] * length, q + dz, v + dv);
          }
          r = 0;
          double scale = std::max(0.0, std::fabs(p[0]));
          double not_finite = 0;  // NaN when a new force is not finite (std::max drops a NaN)
          for (int j = 1; j < N; ++j) {
            r = std::max(r, std::fabs(pn[j] - p[j]));
            scale = std::max(scale, std::fabs(pn[j]));
            not_finite += pn[j] - pn[j];
            p[j] = pn[j];
          }
          if (not_finite != 0) break;  // StepPieces fails the step
          converged = r <= atol + rtol * scale;
          if (converged || it == budget || !std::isfinite(r)) break;  // else StepPieces halves it
        }
        if (!converged) break;
      }
      // EndStateN<N>
      double dz = we.ezz * q + we.ezv * v;
      double dv = we.evz * q + we.evv * v;
      for (int l = 0; l < N; ++l) {
        dz += we.wz[l] * p[l];
        dv += we.wv[l] * p[l];
      }
      const double yq = comp ? dz + qlo : dz;
      const double yv = comp ? dv + vlo : dv;
      const double qt = q + yq, vt = v + yv;
      const double t_end = t_begin + length;
      // resign: a sign may change at the commit (a switch at 0, or not a number, or a
      // history); one that keeps its strict sign does not (the loop below is skipped)
      bool resign = history;
      if (events) {
        switches(t_end, qt, vt);
        bool crossed = false;
        for (int i = 0; i < n_switches; ++i) {
          if (s[i] * sign[i] > 0) continue;
          if (sign[i] != 0 && s[i] * sign[i] < 0) crossed = true;
          resign = true;
        }
        if (crossed) break;  // an event: StepPieces locates it
      }
      if constexpr (N > 1) {
        st.iterations += it;
        st.max_iterations_in_step = std::max(st.max_iterations_in_step, it);
        st.max_residual = std::max(st.max_residual, r);
        st.force_evals += static_cast<int64_t>(it) * (N - 1);
      }
      // Commit
      if (comp) {
        qlo = yq - (qt - q);
        vlo = yv - (vt - v);
      }
      q = qt;
      v = vt;
      if (history) {
        state.q[0] = q;
        state.v[0] = v;
        sys_->CommitHistory(t_end, state.q, state.v, state.history);
      }
      for (int l = 0; l < N; ++l) prev[l] = p[l];
      if (p0_each_step) {
        pending = true;  // evaluated by the next step, or by AdvanceTo at its end (as Commit)
        p0_time = t_end;
      } else {
        p[0] = p[N - 1];  // p at theta = 1 starts the next step
      }
      if (events && history) switches(t_end, q, v);
      if (resign)
        for (int i = 0; i < n_switches; ++i)
          if (s[i] != 0) sign[i] = (s[i] > 0) - (s[i] < 0);
      ++n;
      ++st.steps;
      has_prev = true;
    }
  } catch (...) {
    failure = std::current_exception();
  }
  state.q[0] = q;
  state.v[0] = v;
  state.q_lo[0] = qlo;
  state.v_lo[0] = vlo;
  state.n = n;
  bank_[cur_][0] = p[0];
  for (int l = 0; l < N; ++l) bank_[cur_ ^ 1][l] = prev[l];
  p0_pending_ = pending;
  p0_time_ = p0_time;
  zn_[0][0] = q;  // where a pending P(0) is evaluated
  vn_[0][0] = v;
  has_prev_ = has_prev;
  stats_ = st;
  if (failure) std::rethrow_exception(failure);
}

void ExactModal::StepPieces(State& state) {
  const double t_grid = state.time();
  const bool events = events_;
  double offset = 0.0;       // s done within this grid step
  bool split = false;
  int n_events = 0;
  for (;;) {
    EnsureStartForce(state.n);
    const bool full = (offset == 0.0 && level_ == 0);
    double length = full ? state.h : std::min(state.h - offset, std::ldexp(state.h, -level_));
    const Plan* plan = &main_plan_;
    if (!full) {
      BuildPlan(length, piece_plan_);
      plan = &piece_plan_;
    }
    const double t_begin = t_grid + offset;
    const int level_before = level_;
    SolvePiece(t_begin, state, full, length, plan);
    const bool whole = full && level_ == level_before;  // the grid step in one piece
    EndState(*plan, state, q_trial_, v_trial_);
    double theta_star = 1.0;
    int located = -1;
    if (events) {
      sys_->Switches(t_begin + length, q_trial_, v_trial_, state.history, s_end_);
      bool crossed = false;
      for (int i = 0; i < s_end_.size(); ++i)
        if (sign_[i] != 0 && s_end_[i] * sign_[i] < 0) crossed = true;
      if (crossed) {
        s_full_end_ = s_end_;
        sys_->Switches(t_begin, state.q, state.v, state.history, s_start_);
      }
      for (int i = 0; crossed && i < s_full_end_.size(); ++i) {
        if (sign_[i] == 0 || s_full_end_[i] * sign_[i] >= 0) continue;
        // Illinois: a on the start side, b on the far side
        double a = 0, fa = s_start_[i], b = 1, fb = s_full_end_[i];
        if (fa * sign_[i] <= 0) fa = sign_[i] * 1e-300;
        int side = 0;
        for (int it = 0; it < 100 && (b - a) > 1e-15; ++it) {
          double th = (a * fb - b * fa) / (fb - fa);
          if (!(th > a && th < b)) th = 0.5 * (a + b);
          BuildPlan(th * length, sub_plan_);
          SolveStep(sub_plan_, t_begin, state, false, opt_.max_iterations);
          EndState(sub_plan_, state, q_trial_, v_trial_);
          sys_->Switches(t_begin + th * length, q_trial_, v_trial_, state.history, s_end_);
          const double f = s_end_[i];
          if (f * sign_[i] > 0) {
            a = th;
            fa = f;
            if (side == -1) fb *= 0.5;
            side = -1;
          } else {
            b = th;
            fb = f;
            if (side == +1) fa *= 0.5;
            side = +1;
            if (f == 0) break;
          }
        }
        if (b < theta_star) {
          theta_star = b;
          located = i;
        }
      }
      if (crossed && located < 0) {
        // no root strictly inside: take the piece as it was
        SolveStep(*plan, t_begin, state, whole, opt_.max_iterations);
        EndState(*plan, state, q_trial_, v_trial_);
        s_end_ = s_full_end_;
      }
    }
    if (located < 0 || theta_star >= 1.0) {
      if (located >= 0) {  // the root sits at the piece's end
        SolveStep(*plan, t_begin, state, whole, opt_.max_iterations);
        EndState(*plan, state, q_trial_, v_trial_);
        sys_->Switches(t_begin + length, q_trial_, v_trial_, state.history, s_end_);
      }
      if (!whole && !saved_) SaveGridStart(state);
      Commit(state, t_begin + length);
      // a switch may be defined by the history: its sign after the commit
      if (events && has_history_)
        sys_->Switches(t_begin + length, state.q, state.v, state.history, s_end_);
      if (events)
        for (int i = 0; i < s_end_.size(); ++i)
          if (s_end_[i] != 0) sign_[i] = (s_end_[i] > 0) - (s_end_[i] < 0);
      if (whole) break;
      offset += length;
      split = true;
      if (offset >= state.h * (1.0 - 1e-15)) break;
      continue;
    }
    // split: integrate to the event and continue from there
    BuildPlan(theta_star * length, sub_plan_);
    SolveStep(sub_plan_, t_begin, state, false, opt_.max_iterations);
    EndState(sub_plan_, state, q_trial_, v_trial_);
    if (!saved_) SaveGridStart(state);
    Commit(state, t_begin + theta_star * length);
    offset += theta_star * length;
    split = true;
    ++stats_.events;
    const int old_sign = sign_[located];
    sys_->Switches(t_grid + offset, state.q, state.v, state.history, s_start_);
    for (int i = 0; i < s_start_.size(); ++i)
      if (s_start_[i] != 0) sign_[i] = (s_start_[i] > 0) - (s_start_[i] < 0);
    sign_[located] = -old_sign;  // crossed, even if the end state sits on the surface
    if (++n_events >= opt_.max_events_per_step) {
      std::ostringstream os;
      os << "exact integrator: more than " << opt_.max_events_per_step
         << " switching events in one step at t = " << t_grid << " s (grid step " << state.n
         << "): the contact chatters; reduce dt_s";
      throw StepFailure(os.str(), t_grid, state.n);
    }
    if (offset >= state.h * (1.0 - 1e-15)) break;
  }
  ++state.n;
  ++stats_.steps;
  has_prev_ = !split;
}

void ExactModal::Commit(State& state, double t_end) {
  // q_trial_, v_trial_ and yq_, yv_ hold the end state from EndState()
  double* q = state.q.data();
  double* v = state.v.data();
  double* qlo = state.q_lo.data();
  double* vlo = state.v_lo.data();
  for (int i = 0; i < n_; ++i) {
    if (opt_.compensated) {
      qlo[i] = yq_[i] - (q_trial_[i] - q[i]);
      vlo[i] = yv_[i] - (v_trial_[i] - v[i]);
    }
    q[i] = q_trial_[i];
    v[i] = v_trial_[i];
  }
  // an accepted (sub)step: the history follows it, and p at its end is re-evaluated
  // with the new history (a term's force may change when its history does)
  if (has_history_) sys_->CommitHistory(t_end, state.q, state.v, state.history);
  // this step's polynomial, for the next step's first guess
  cur_ ^= 1;
  if (m_ == 0 || has_history_) {
    zn_[0] = state.q;
    vn_[0] = state.v;
    p0_pending_ = true;  // evaluated by the next (sub)step, or by AdvanceTo at its end
    p0_time_ = t_end;
  } else {
    CopyForces(Pprev(m_), P(0));  // p at theta = 1 starts the next step
  }
}

void ExactModal::AdvanceTo(State& state, int64_t n_target) {
  RQ_VERIFY(sys_ != nullptr, "ExactModal::AdvanceTo before Initialize");
  RQ_VERIFY(n_target >= state.n, "cannot advance backwards: at step " << state.n
                                                                      << ", asked for " << n_target);
  if (!last_.Matches(state)) Initialize(*sys_, state);  // the state was changed outside
  history_ = &state.history;
  if (has_history_ && state.history.size() != sys_->HistorySize()) Initialize(*sys_, state);
  try {
    Steps(state, n_target);
    EnsureStartForce(state.n);  // p at the grid point, for its acceleration
  } catch (...) {
    // the state is the last grid point reached: start afresh there, so that its a is
    // consistent, where f can be evaluated there (the original failure is rethrown)
    last_.Invalidate();
    try {
      Initialize(*sys_, state);
    } catch (...) {
    }
    throw;
  }
  SetAcceleration(state);
  last_.Record(state);
}

}  // namespace rq
