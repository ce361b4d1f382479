#include "solvers/sundials_common.h"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace rq::sundials {

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr)
    throw InternalError("SUNContext_Create failed");
}

Context::~Context() {
  if (ctx_ != nullptr) SUNContext_Free(&ctx_);
}

VectorPtr MakeVector(sunindextype n, SUNContext ctx) {
  VectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw InternalError("N_VNew_Serial(" + std::to_string(n) + ") failed");
  N_VConst(0.0, v.get());
  return v;
}

std::string TakeFlagName(char* malloced_name) {
  std::string name = malloced_name != nullptr ? malloced_name : "UNKNOWN_FLAG";
  std::free(malloced_name);
  return name;
}

void ErrorLog::Handler(int error_code, const char* module, const char* function, char* msg,
                       void* data) {
  // runs inside SUNDIALS: nothing may escape.
  try {
    auto* log = static_cast<ErrorLog*>(data);
    if (error_code >= 0) {  // CV_WARNING / IDA_WARNING
      ++log->warnings_;
      return;
    }
    log->last_error_ = std::string(module != nullptr ? module : "") +
                       "::" + (function != nullptr ? function : "") + ": " +
                       (msg != nullptr ? msg : "");
  } catch (...) {
  }
}

void CheckCall(const SolverNames& names, int flag, const char* call, const ErrorLog& log) {
  if (flag < 0)
    throw InternalError(std::string(names.id) + ": " + call + " returned " + names.FlagName(flag) +
                        (log.last_error().empty() ? "" : ": " + log.last_error()));
}

void MassSolver::Factor(const SecondOrderSystem& sys) {
  const SparseMatrix& m = sys.mass();
  const int n = sys.size();
  if (sys.is_modal()) {
    kind_ = Kind::kIdentity;
    return;
  }
  // diagonal (lumped) mass: M^-1 keeps every sparsity pattern
  bool diagonal = true, identity = true;
  Vector d = Vector::Zero(n);
  for (int c = 0; c < m.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(m, c); it; ++it) {
      if (it.row() != it.col() && it.value() != 0.0) diagonal = false;
      if (it.row() == it.col()) d[c] += it.value();
    }
  if (diagonal) {
    for (int i = 0; i < n; ++i) {
      if (!(d[i] != 0.0))
        throw InputError("mass matrix is singular: M(" + std::to_string(i) + "," +
                         std::to_string(i) + ") = 0 on a diagonal mass matrix");
      if (d[i] != 1.0) identity = false;
    }
    kind_ = identity ? Kind::kIdentity : Kind::kDiagonal;
    inv_diag_ = d.cwiseInverse();
    return;
  }
  // LDL^T reads one triangle only: use it for a symmetric M
  const SparseMatrix mt = m.transpose();
  const double asym = (m - mt).norm();
  if (asym <= 1e-14 * m.norm()) {
    ldlt_.compute(m);  // AMD ordering: P is always set
    if (ldlt_.info() == Eigen::Success && ldlt_.permutationP().size() == n) {
      kind_ = Kind::kLdlt;
      work_.setZero(n);
      return;
    }
  }
  lu_.compute(m);
  if (lu_.info() != Eigen::Success)
    throw InputError("mass matrix (" + std::to_string(n) + " x " + std::to_string(n) +
                     ") is singular: M q'' = f - C q' - K q cannot be solved for q''");
  kind_ = Kind::kLu;
}

void MassSolver::Solve(const Vector& b, Eigen::Ref<Vector> x) const {
  switch (kind_) {
    case Kind::kIdentity:
      x = b;
      return;
    case Kind::kDiagonal:
      x = inv_diag_.cwiseProduct(b);
      return;
    case Kind::kLdlt:
      // P^T L D L^T P x = b step by step: Eigen's own solve permutes in place, which
      // allocates a mask
      work_ = ldlt_.permutationP() * b;
      ldlt_.matrixL().solveInPlace(work_);
      work_.array() /= ldlt_.vectorD().array();
      ldlt_.matrixU().solveInPlace(work_);
      x = ldlt_.permutationPinv() * work_;
      return;
    case Kind::kLu:
      x = lu_.solve(b);
      return;
  }
}

SparseMatrix MassSolver::Solve(const SparseMatrix& b) const {
  switch (kind_) {
    case Kind::kIdentity:
      return b;
    case Kind::kDiagonal:
      return inv_diag_.asDiagonal() * b;
    case Kind::kLdlt: {
      SparseMatrix x = ldlt_.solve(b);
      return x;
    }
    case Kind::kLu: {
      SparseMatrix x = lu_.solve(b);
      return x;
    }
  }
  return b;
}

void ThrowIfNotFinite(const char* id, double t, const Vector& f) {
  for (int i = 0; i < f.size(); ++i) {
    if (std::isfinite(f[i])) continue;
    throw StepFailure(std::string(id) + ": the force f_" + std::to_string(i) + " = " + Num(f[i]) +
                          " N at t = " + Num(t) + " s is not finite",
                      t, -1);
  }
}

void EvalAcceleration(const char* id, const SecondOrderSystem& sys, const MassSolver& mass,
                      double t, const Vector& q, const Vector& v, const Vector& history,
                      Vector& f, Vector& rhs, Vector& acc, int64_t& force_evals) {
  sys.Force(t, q, v, history, f);
  ++force_evals;
  ThrowIfNotFinite(id, t, f);
  rhs = f;
  rhs.noalias() -= sys.damping() * v;
  rhs.noalias() -= sys.stiffness() * q;
  mass.Solve(rhs, acc);
}

std::string Num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

void CheckSetup(const std::string& solver, const CommonOptions& o, const SecondOrderSystem& sys,
                const State& state) {
  const int n = sys.size();
  auto bad = [&](const std::string& what) { throw InputError(solver + ": " + what); };
  if (!(o.rtol >= 0.0)) bad("options.rtol must be >= 0, got " + Num(o.rtol));
  if (!(o.atol > 0.0)) bad("options.atol must be > 0, got " + Num(o.atol));
  if (!(o.max_step_s >= 0.0))
    bad("options.max_step_s must be >= 0 (0 = none), got " + Num(o.max_step_s));
  if (o.max_num_steps <= 0)
    bad("options.max_num_steps must be > 0, got " + std::to_string(o.max_num_steps));
  if (o.max_order < 0 || o.max_order > o.order_cap)
    bad("options.max_order must be 0 (solver default) or 1.." + std::to_string(o.order_cap) +
        ", got " + std::to_string(o.max_order));
  if (state.q.size() != n || state.v.size() != n)
    bad("state.q and state.v must have " + std::to_string(n) + " entries, got " +
        std::to_string(state.q.size()) + " and " + std::to_string(state.v.size()));
  CheckGridStep(solver, state.h);
  if (o.sparse && !sys.HasForceJacobian()) {
    std::string missing;
    for (const auto& term : sys.force_terms())
      if (!term->HasJacobian()) missing += (missing.empty() ? "'" : ", '") + term->Name() + "'";
    bad("options.sparse needs the force Jacobian, but force term " + missing +
        " has none; use sparse = false for difference quotients");
  }
}

void CheckGridStep(const std::string& solver, double h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw InputError(solver + ": state.h must be a positive grid step in s, got " + Num(h));
}

void LoadState(const State& state, int n, double* y) {
  Eigen::Map<Vector> q(y, n), v(y + n, n);
  q = state.q;
  v = state.v;
  if (state.q_lo.size() == n) q += state.q_lo;
  if (state.v_lo.size() == n) v += state.v_lo;
}

void StoreGridPoint(int64_t k, const Vector& q, const Vector& v, const Vector& a, State& state) {
  state.q = q;
  state.v = v;
  state.a = a;
  state.q_lo.resize(0);
  state.v_lo.resize(0);
  state.n = k;
}

void LastPoint::Record(const State& state) {
  valid_ = state.q_lo.size() == 0 && state.v_lo.size() == 0;
  n_ = state.n;
  t0_ = state.t0;
  h_ = state.h;
  q_ = state.q;
  v_ = state.v;
}

bool LastPoint::Matches(const State& state) const {
  return valid_ && state.n == n_ && state.t0 == t0_ && state.h == h_ &&
         state.q.size() == q_.size() && state.v.size() == v_.size() && state.q_lo.size() == 0 &&
         state.v_lo.size() == 0 && state.q == q_ && state.v == v_;
}

void FixedStepWeights(N_Vector y, N_Vector w, double rtol, double atol) {
  const sunindextype len = N_VGetLength(y);
  const double* yd = N_VGetArrayPointer(y);
  double* wd = N_VGetArrayPointer(w);
  for (sunindextype i = 0; i < len; ++i)
    wd[i] = kFixedStepWeightScale / (rtol * std::abs(yd[i]) + atol);
}

void CheckStepHeld(const SolverNames& names, double h, double tout, int64_t k, long steps,
                   double hlast) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  if (steps != 1 ||
      std::abs(hlast - h) > kStepHoldTolerance * h + kStepHoldUlps * kEps * std::abs(tout)) {
    std::ostringstream os;
    os << names.title << " could not hold the fixed step h=" << Num(h) << " at t=" << Num(tout)
       << ": it took " << steps << " internal steps to reach grid step " << k
       << ", the last of size " << Num(hlast) << " s";
    throw StepFailure(os.str(), tout, k);
  }
}

void ThrowSolveFailure(const SolverNames& names, int flag, const ErrorLog& log, bool fixed_step,
                       double h, double tcur, int64_t k, double tout, int64_t from) {
  std::ostringstream os;
  if (fixed_step)
    os << names.title << " could not hold the fixed step h=" << Num(h) << " at t=" << Num(tcur)
       << ": ";
  else
    os << names.id << " failed at t=" << Num(tcur) << " s: ";
  os << names.FlagName(flag) << " while advancing to grid step " << k << " (t=" << Num(tout)
     << " s); state left at grid step " << from;
  if (!log.last_error().empty()) os << ": " << log.last_error();
  throw StepFailure(os.str(), tcur, k);
}

IntegratorStats AddStats(IntegratorStats base, long steps, long iterations, long jacobian_evals,
                         long rejected, int64_t force_evals) {
  base.steps += steps;
  base.iterations += iterations;
  base.jacobian_evals += jacobian_evals;
  base.rejected += rejected;
  base.force_evals = force_evals;
  return base;
}

void DifferenceJacobian::Resize(int n) {
  f0_.setZero(n);
  f1_.setZero(n);
  x_.setZero(n);
  dense_.setZero(n, n);
}

void DifferenceJacobian::Evaluate(const SecondOrderSystem& sys, double t, const Vector& q,
                                  const Vector& v, const Vector& history, double rtol,
                                  double atol, SparseMatrix& dfdq, SparseMatrix& dfdv,
                                  int64_t& force_evals) {
  const double sqrt_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  const double floor = atol / std::max(rtol, sqrt_eps);
  const int n = sys.size();
  sys.Force(t, q, v, history, f0_);
  ++force_evals;
  // column j of df/dx from x + inc e_j, x = q then v
  auto columns = [&](const Vector& x0, bool is_q, SparseMatrix& out) {
    x_ = x0;
    for (int j = 0; j < n; ++j) {
      const double xj = x0[j];
      x_[j] = xj + sqrt_eps * std::max(std::abs(xj), floor);
      const double inc = x_[j] - xj;  // exactly representable
      if (is_q)
        sys.Force(t, x_, v, history, f1_);
      else
        sys.Force(t, q, x_, history, f1_);
      ++force_evals;
      dense_.col(j) = (f1_ - f0_) / inc;
      x_[j] = xj;
    }
    out = dense_.sparseView();
  };
  columns(q, true, dfdq);
  columns(v, false, dfdv);
}

void HistoryCommit::Commit(const SecondOrderSystem& sys, double t, const double* y, int n) {
  q_ = Eigen::Map<const Vector>(y, n);
  v_ = Eigen::Map<const Vector>(y + n, n);
  sys.CommitHistory(t, q_, v_, history_);
}

NonlinearSolverPtr MakeNewton(N_Vector y, SUNContext ctx) {
  NonlinearSolverPtr nls(SUNNonlinSol_Newton(y, ctx));
  if (!nls) throw InternalError("SUNNonlinSol_Newton failed");
  return nls;
}

void MakeLinearSolver(bool sparse, const SecondOrderSystem& sys, sunindextype nn, N_Vector y,
                      SUNContext ctx, MatrixPtr& a, LinearSolverPtr& ls) {
  if (sparse) {
    const sunindextype nnz_guess =
        2 * nn + sys.stiffness().nonZeros() + sys.damping().nonZeros() + sys.mass().nonZeros();
    a.reset(SUNSparseMatrix(nn, nn, nnz_guess, CSC_MAT, ctx));
    if (!a) throw InternalError("SUNSparseMatrix failed");
    ls.reset(SUNLinSol_KLU(y, a.get(), ctx));
    if (!ls) throw InternalError("SUNLinSol_KLU failed");
  } else {
    a.reset(SUNDenseMatrix(nn, nn, ctx));
    if (!a) throw InternalError("SUNDenseMatrix failed");
    ls.reset(SUNLinSol_Dense(y, a.get(), ctx));
    if (!ls) throw InternalError("SUNLinSol_Dense failed");
  }
}

void AddBlock(const SparseMatrix& b, int row0, int col0, double scale, Triplets& t) {
  for (int c = 0; c < b.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(b, c); it; ++it)
      t.emplace_back(row0 + it.row(), col0 + it.col(), scale * it.value());
}

void WriteDense(const SparseMatrix& j, SUNMatrix a) {
  const sunindextype n = SUNDenseMatrix_Rows(a);
  RQ_VERIFY(n == j.rows() && n == j.cols() && SUNDenseMatrix_Columns(a) == n,
            "dense Jacobian is " << n << " x " << SUNDenseMatrix_Columns(a) << ", got " << j.rows()
                                 << " x " << j.cols());
  Eigen::Map<Matrix> dst(SUNDenseMatrix_Data(a), n, n);  // column major, like SUNDIALS
  dst.setZero();
  for (int c = 0; c < j.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(j, c); it; ++it) dst(it.row(), it.col()) += it.value();
}

namespace {

// true when every structural entry of j is in pattern (both n x n, sorted columns).
bool Covers(const SparseMatrix& pattern, const SparseMatrix& j) {
  for (int c = 0; c < j.outerSize(); ++c) {
    SparseMatrix::InnerIterator p(pattern, c);
    for (SparseMatrix::InnerIterator it(j, c); it; ++it) {
      while (p && p.row() < it.row()) ++p;
      if (!p || p.row() != it.row()) return false;
    }
  }
  return true;
}

}  // namespace

bool GrowingPattern::Write(const SparseMatrix& j, SUNMatrix a) {
  const Eigen::Index n = j.rows();
  RQ_VERIFY(j.cols() == n && SUNSparseMatrix_Rows(a) == n && SUNSparseMatrix_Columns(a) == n,
            "sparse Jacobian is " << SUNSparseMatrix_Rows(a) << " x " << SUNSparseMatrix_Columns(a)
                                  << ", got " << j.rows() << " x " << j.cols());
  RQ_VERIFY(SUNSparseMatrix_SparseType(a) == CSC_MAT, "KLU Jacobian must be CSC");
  bool grew = false;
  if (pattern_.rows() != n || !Covers(pattern_, j)) {
    Triplets t;
    t.reserve(static_cast<size_t>(pattern_.nonZeros() + j.nonZeros() + n));
    for (Eigen::Index i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
    if (pattern_.rows() == n)
      for (int c = 0; c < pattern_.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(pattern_, c); it; ++it)
          t.emplace_back(it.row(), it.col(), 1.0);
    for (int c = 0; c < j.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(j, c); it; ++it) t.emplace_back(it.row(), it.col(), 1.0);
    pattern_.resize(n, n);
    pattern_.setFromTriplets(t.begin(), t.end());
    pattern_.makeCompressed();
    grew = true;
  }
  const sunindextype nnz = pattern_.nonZeros();
  if (SUNSparseMatrix_NNZ(a) < nnz && SUNSparseMatrix_Reallocate(a, nnz) != 0)
    throw InternalError("SUNSparseMatrix_Reallocate(" + std::to_string(nnz) + ") failed");
  sunindextype* col_ptr = SUNSparseMatrix_IndexPointers(a);
  sunindextype* row_idx = SUNSparseMatrix_IndexValues(a);
  sunrealtype* data = SUNSparseMatrix_Data(a);
  sunindextype k = 0;
  for (int c = 0; c < pattern_.outerSize(); ++c) {
    col_ptr[c] = k;
    SparseMatrix::InnerIterator it(j, c);
    for (SparseMatrix::InnerIterator p(pattern_, c); p; ++p, ++k) {
      double value = 0.0;
      while (it && it.row() == p.row()) {  // duplicates in j (uncompressed input) add up
        value += it.value();
        ++it;
      }
      row_idx[k] = p.row();
      data[k] = value;
    }
  }
  col_ptr[n] = k;
  return grew;
}

int SlotOf(const SparseMatrix& m, int r, int c) {
  const int* inner = m.innerIndexPtr();
  const int* end = inner + m.outerIndexPtr()[c + 1];
  const int* s = std::lower_bound(inner + m.outerIndexPtr()[c], end, r);
  return s != end && *s == r ? static_cast<int>(s - inner) : -1;
}

void MapTriplets(const Triplets& t, const SparseMatrix& m, std::vector<int>& slot,
                 std::vector<char>& first) {
  RQ_VERIFY(m.isCompressed(), "Jacobian block is not compressed");
  slot.resize(t.size());
  first.assign(t.size(), 0);
  std::vector<char> seen(static_cast<size_t>(m.nonZeros()), 0);
  for (size_t k = 0; k < t.size(); ++k) {
    const int s = SlotOf(m, t[k].row(), t[k].col());
    RQ_VERIFY(s >= 0, "a Jacobian triplet has no slot");
    slot[k] = s;
    first[k] = !seen[static_cast<size_t>(s)];
    seen[static_cast<size_t>(s)] = 1;
  }
}

void SumTriplets(const Triplets& t, const std::vector<int>& slot, const std::vector<char>& first,
                 Vector& values) {
  double* out = values.data();
  for (size_t k = 0; k < t.size(); ++k) {
    if (first[k])
      out[slot[k]] = t[k].value();
    else
      out[slot[k]] += t[k].value();
  }
}

bool SamePattern(const Triplets& a, const Triplets& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].row() != b[i].row() || a[i].col() != b[i].col()) return false;
  return true;
}

void MapTargets(bool sparse, const SparseMatrix& jac, const GrowingPattern& pattern,
                std::vector<int>& target) {
  RQ_VERIFY(jac.isCompressed(), "iteration matrix is not compressed");
  target.resize(static_cast<size_t>(jac.nonZeros()));
  const int rows = static_cast<int>(jac.rows());
  size_t s = 0;
  for (int c = 0; c < jac.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(jac, c); it; ++it, ++s) {
      const int r = static_cast<int>(it.row());
      int t = r + c * rows;
      if (sparse) {
        t = SlotOf(pattern.pattern(), r, c);
        RQ_VERIFY(t >= 0, "the Jacobian pattern does not cover the iteration matrix");
      }
      target[s] = t;
    }
}

void WriteValues(bool sparse, const GrowingPattern& pattern, const std::vector<int>& target,
                 const Vector& values, SUNMatrix a) {
  double* data = nullptr;
  if (sparse) {
    const SparseMatrix& p = pattern.pattern();
    sunindextype* col_ptr = SUNSparseMatrix_IndexPointers(a);
    sunindextype* row_idx = SUNSparseMatrix_IndexValues(a);
    for (Eigen::Index c = 0; c <= p.outerSize(); ++c) col_ptr[c] = p.outerIndexPtr()[c];
    for (Eigen::Index i = 0; i < p.nonZeros(); ++i) row_idx[i] = p.innerIndexPtr()[i];
    data = SUNSparseMatrix_Data(a);
    std::fill(data, data + p.nonZeros(), 0.0);
  } else {
    const sunindextype n = SUNDenseMatrix_Rows(a);
    data = SUNDenseMatrix_Data(a);
    std::fill(data, data + n * SUNDenseMatrix_Columns(a), 0.0);
  }
  const double* v = values.data();
  for (size_t s = 0; s < target.size(); ++s) data[target[s]] = 0.0 + v[s];
}

void WriteJacobian(const SolverNames& names, bool sparse, const SparseMatrix& jac, SUNMatrix a,
                   GrowingPattern& pattern, SUNLinearSolver ls) {
  if (!sparse) {
    WriteDense(jac, a);
    return;
  }
  if (pattern.Write(jac, a)) {
    // new structural entries (a contact closed): KLU redoes its symbolic analysis
    if (SUNLinSol_KLUReInit(ls, a, SUNSparseMatrix_NNZ(a), SUNKLU_REINIT_PARTIAL) != 0)
      throw InternalError(std::string(names.id) + ": SUNLinSol_KLUReInit failed");
  }
}

}  // namespace rq::sundials
