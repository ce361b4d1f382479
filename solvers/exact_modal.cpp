#include "solvers/exact_modal.h"

#include <algorithm>
#include <cmath>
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

inline void KahanAdd(double& sum, double& lo, double increment) {
  const double y = increment + lo;
  const double t = sum + y;
  lo = y - (t - sum);
  sum = t;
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
    os << "integrator.dt_s: expected a step > 0, got " << state.h;
    throw InputError(os.str());
  }
  sys_ = &sys;
  n_ = sys.size();
  RQ_VERIFY(state.q.size() == n_ && state.v.size() == n_,
            "state has " << state.q.size() << " dofs, system " << n_);
  c_diag_ = Vector(sys.damping().diagonal());
  k_diag_ = sys.omega_squared();
  c_off_ = sys.damping();
  for (int k = 0; k < c_off_.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(c_off_, k); it; ++it)
      if (it.row() == it.col()) it.valueRef() = 0.0;
  c_off_.prune(0.0);
  has_off_ = c_off_.nonZeros() > 0;

  for (int j = 0; j < kMaxNodes; ++j) {
    P_[j] = Vector::Zero(n_);
    P_prev_[j] = Vector::Zero(n_);
    P_new_[j] = Vector::Zero(n_);
    zn_[j] = Vector::Zero(n_);
    vn_[j] = Vector::Zero(n_);
  }
  f_buf_ = Vector::Zero(n_);
  q_trial_ = Vector::Zero(n_);
  v_trial_ = Vector::Zero(n_);
  if (state.q_lo.size() != n_) state.q_lo = Vector::Zero(n_);
  if (state.v_lo.size() != n_) state.v_lo = Vector::Zero(n_);
  BuildPlan(state.h, main_plan_);

  zn_[0] = state.q;
  vn_[0] = state.v;
  EvalNodeForce(state.time(), 0);
  P_[0] = P_new_[0];
  has_prev_ = false;
  sign_.assign(sys.NumSwitches(), 0);
  if (sys.NumSwitches() > 0) {
    sys.Switches(state.time(), state.q, state.v, s_start_);
    for (int i = 0; i < s_start_.size(); ++i) sign_[i] = (s_start_[i] > 0) - (s_start_[i] < 0);
  }
  state.a = P_[0] - c_diag_.cwiseProduct(state.v) - k_diag_.cwiseProduct(state.q);
  last_n_ = state.n;
}

void ExactModal::EvalNodeForce(double t, int node) {
  sys_->Force(t, zn_[node], vn_[node], P_new_[node]);
  if (has_off_) P_new_[node].noalias() -= c_off_ * vn_[node];
  ++stats_.force_evals;
}

int ExactModal::SolveStep(const Plan& plan, double t_begin, const State& state, bool predict) {
  if (m_ == 0) return 0;  // explicit: p = P_[0] over the step
  if (predict && has_prev_) {
    for (int j = 1; j < nodes_; ++j) {
      P_[j].setZero();
      for (int l = 0; l < nodes_; ++l) P_[j] += extrap_[j][l] * P_prev_[l];
    }
  } else {
    for (int j = 1; j < nodes_; ++j) P_[j] = P_[0];
  }
  const double* q0 = state.q.data();
  const double* v0 = state.v.data();
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    for (int j = 1; j < nodes_; ++j) {
      const NodeWeights* w = &plan.weights[static_cast<size_t>(j - 1) * n_];
      double* zq = zn_[j].data();
      double* zv = vn_[j].data();
      for (int i = 0; i < n_; ++i) {
        double dz = w[i].ezz * q0[i] + w[i].ezv * v0[i];
        double dv = w[i].evz * q0[i] + w[i].evv * v0[i];
        for (int l = 0; l < nodes_; ++l) {
          dz += w[i].wz[l] * P_[l][i];
          dv += w[i].wv[l] * P_[l][i];
        }
        zq[i] = q0[i] + dz;
        zv[i] = v0[i] + dv;
      }
      EvalNodeForce(t_begin + theta_[j] * plan.length, j);
    }
    double r = 0, scale = P_[0].cwiseAbs().maxCoeff();
    for (int j = 1; j < nodes_; ++j) {
      r = std::max(r, (P_new_[j] - P_[j]).cwiseAbs().maxCoeff());
      scale = std::max(scale, P_new_[j].cwiseAbs().maxCoeff());
      std::swap(P_[j], P_new_[j]);
    }
    if (r <= opt_.force_atol + opt_.force_rtol * scale) {
      stats_.iterations += it;
      stats_.max_iterations_in_step = std::max(stats_.max_iterations_in_step, it);
      stats_.max_residual = std::max(stats_.max_residual, r);
      return it;
    }
    if (it == opt_.max_iterations || !std::isfinite(r)) {
      std::ostringstream os;
      os.precision(6);
      os << "exact integrator: the unbalanced force did not converge at t = " << t_begin
         << " s (grid step " << state.n << "): |dP| = " << r << " N after " << it
         << " iterations, tolerance " << opt_.force_atol + opt_.force_rtol * scale << " N";
      throw StepFailure(os.str(), t_begin, state.n);
    }
  }
  return 0;  // unreachable
}

void ExactModal::EndState(const Plan& plan, const State& state, Vector& q, Vector& v) const {
  const int last = std::max(m_, 1) - 1;
  const NodeWeights* w = &plan.weights[static_cast<size_t>(last) * n_];
  for (int i = 0; i < n_; ++i) {
    double dz = w[i].ezz * state.q[i] + w[i].ezv * state.v[i];
    double dv = w[i].evz * state.q[i] + w[i].evv * state.v[i];
    for (int l = 0; l < nodes_; ++l) {
      dz += w[i].wz[l] * P_[l][i];
      dv += w[i].wv[l] * P_[l][i];
    }
    // as Commit adds it, so that a trial end state and the committed one agree bit for bit
    q[i] = state.q[i] + (dz + state.q_lo[i]);
    v[i] = state.v[i] + (dv + state.v_lo[i]);
  }
}

void ExactModal::Step(State& state) {
  const double t_grid = state.time();
  const bool events = opt_.locate_events && sys_->NumSwitches() > 0;
  double offset = 0.0;       // s done within this grid step
  bool split = false;
  for (int ev = 0;; ++ev) {
    const bool full = (offset == 0.0);
    const double length = full ? state.h : state.h - offset;
    const Plan* plan = &main_plan_;
    if (!full) {
      BuildPlan(length, sub_plan_);
      plan = &sub_plan_;
    }
    const double t_begin = t_grid + offset;
    SolveStep(*plan, t_begin, state, full);
    double theta_star = 1.0;
    int located = -1;
    if (events) {
      EndState(*plan, state, q_trial_, v_trial_);
      sys_->Switches(t_begin + length, q_trial_, v_trial_, s_end_);
      sys_->Switches(t_begin, state.q, state.v, s_start_);
      for (int i = 0; i < s_end_.size(); ++i) {
        if (sign_[i] == 0 || s_end_[i] * sign_[i] >= 0) continue;
        // Illinois: a on the start side, b on the far side
        double a = 0, fa = s_start_[i], b = 1, fb = s_end_[i];
        if (fa * sign_[i] <= 0) fa = sign_[i] * 1e-300;
        int side = 0;
        for (int it = 0; it < 100 && (b - a) > 1e-15; ++it) {
          double th = (a * fb - b * fa) / (fb - fa);
          if (!(th > a && th < b)) th = 0.5 * (a + b);
          BuildPlan(th * length, sub_plan_);
          SolveStep(sub_plan_, t_begin, state, false);
          EndState(sub_plan_, state, q_trial_, v_trial_);
          sys_->Switches(t_begin + th * length, q_trial_, v_trial_, s_end_);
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
        // restore s_end_ for the remaining switches of the full trial
        EndState(*plan, state, q_trial_, v_trial_);
        sys_->Switches(t_begin + length, q_trial_, v_trial_, s_end_);
      }
    }
    if (located < 0 || theta_star >= 1.0) {
      Commit(state, *plan, t_begin + length);
      if (events)
        for (int i = 0; i < s_end_.size(); ++i)
          if (s_end_[i] != 0) sign_[i] = (s_end_[i] > 0) - (s_end_[i] < 0);
      break;
    }
    // split: integrate to the event and continue from there
    BuildPlan(theta_star * length, sub_plan_);
    SolveStep(sub_plan_, t_begin, state, false);
    Commit(state, sub_plan_, t_begin + theta_star * length);
    offset += theta_star * length;
    split = true;
    ++stats_.events;
    const int old_sign = sign_[located];
    sys_->Switches(t_grid + offset, state.q, state.v, s_start_);
    for (int i = 0; i < s_start_.size(); ++i)
      if (s_start_[i] != 0) sign_[i] = (s_start_[i] > 0) - (s_start_[i] < 0);
    sign_[located] = -old_sign;  // crossed, even if the end state sits on the surface
    if (ev + 1 >= opt_.max_events_per_step) {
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

void ExactModal::Commit(State& state, const Plan& plan, double t_end) {
  const int last = std::max(m_, 1) - 1;
  const NodeWeights* w = &plan.weights[static_cast<size_t>(last) * n_];
  double* q = state.q.data();
  double* v = state.v.data();
  double* qlo = state.q_lo.data();
  double* vlo = state.v_lo.data();
  for (int i = 0; i < n_; ++i) {
    double dz = w[i].ezz * q[i] + w[i].ezv * v[i];
    double dv = w[i].evz * q[i] + w[i].evv * v[i];
    for (int l = 0; l < nodes_; ++l) {
      dz += w[i].wz[l] * P_[l][i];
      dv += w[i].wv[l] * P_[l][i];
    }
    if (opt_.compensated) {
      KahanAdd(q[i], qlo[i], dz);
      KahanAdd(v[i], vlo[i], dv);
    } else {
      q[i] += dz;
      v[i] += dv;
    }
  }
  // the polynomial of this step, for the next step's first guess
  for (int j = 0; j < nodes_; ++j) P_prev_[j] = P_[j];
  if (m_ == 0) {
    zn_[0] = state.q;
    vn_[0] = state.v;
    EvalNodeForce(t_end, 0);
    P_[0] = P_new_[0];
  } else {
    P_[0] = P_[m_];  // p at theta = 1 starts the next step
  }
}

void ExactModal::AdvanceTo(State& state, int64_t n_target) {
  RQ_VERIFY(sys_ != nullptr, "ExactModal::AdvanceTo before Initialize");
  RQ_VERIFY(n_target >= state.n, "cannot advance backwards: at step " << state.n
                                                                      << ", asked for " << n_target);
  if (state.n != last_n_) Initialize(*sys_, state);  // the state was changed outside
  while (state.n < n_target) Step(state);
  state.a = P_[0] - c_diag_.cwiseProduct(state.v) - k_diag_.cwiseProduct(state.q);
  // (P_[0] already holds -C_off v)
  last_n_ = state.n;
}

}  // namespace rq
