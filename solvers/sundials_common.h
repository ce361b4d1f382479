// solvers/sundials_common.h: what the CVODE and IDA adapters share: ownership of
// SUNDIALS objects (RAII), return-flag names, the guard that keeps C++ exceptions out
// of SUNDIALS' C frames, SUNDIALS' own error messages, the constant mass-matrix solve
// M x = b and the acceleration of eq. (1), the linear solvers and the copy of an Eigen
// Jacobian into a SUNDIALS dense or CSC matrix, the fixed-step mode's error weights and
// hold check, the failure messages, and the stepping from grid point to grid point.
//
// this header is private to solvers/sundials_*.cpp: the public headers (cvode, ida)
// include no SUNDIALS header.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "core/second_order_system.h"
#include "core/verify.h"
#include "solvers/integrator.h"

namespace rq::sundials {

// one SUNContext, freed last (declare it before every object created from it).
class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix a) const { SUNMatDestroy(a); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;

// a serial vector of length n; throws InternalError when SUNDIALS cannot allocate it.
VectorPtr MakeVector(sunindextype n, SUNContext ctx);

// views of a serial vector's data (no copy).
inline Eigen::Map<Vector> View(N_Vector v) {
  return Eigen::Map<Vector>(N_VGetArrayPointer(v), N_VGetLength(v));
}

// the name CVodeGetReturnFlagName / IDAGetReturnFlagName returned; they malloc it,
// this frees it.
std::string TakeFlagName(char* malloced_name);

// how an adapter is named in its messages.
struct SolverNames {
  const char* id;     // "cvode", "ida": InputError, InternalError, adaptive-mode failures
  const char* title;  // "CVODE", "IDA": fixed-step failures
  char* (*flag_name)(long int);  // CVodeGetReturnFlagName, IDAGetReturnFlagName
  std::string FlagName(int flag) const { return TakeFlagName(flag_name(flag)); }
};

// keeps C++ exceptions out of SUNDIALS' C frames. a callback runs its body through
// Run(): on an exception the first one is stored and -1 (unrecoverable) goes back to
// SUNDIALS; once one is stored every later callback fails at once. after the solver
// returns, RethrowIfFailed() throws the original exception.
class CallbackGuard {
 public:
  template <class Body>
  int Run(Body&& body) noexcept {
    if (error_) return -1;
    try {
      body();
      return 0;
    } catch (...) {
      error_ = std::current_exception();
      return -1;
    }
  }
  bool failed() const { return error_ != nullptr; }
  void RethrowIfFailed() {
    if (!error_) return;
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }

 private:
  std::exception_ptr error_;
};

// takes SUNDIALS' own error and warning messages instead of letting them go to stderr;
// the adapters put the last error into the StepFailure they throw.
class ErrorLog {
 public:
  // matches CVErrHandlerFn and IDAErrHandlerFn; data is the ErrorLog.
  static void Handler(int error_code, const char* module, const char* function, char* msg,
                      void* data);
  const std::string& last_error() const { return last_error_; }
  long warnings() const { return warnings_; }
  void Clear() { last_error_.clear(); }

 private:
  std::string last_error_;
  long warnings_ = 0;
};

// throws InternalError "<id>: <call> returned <flag name>[: <SUNDIALS' last error>]"
// when flag (the return of a SUNDIALS call) is negative.
void CheckCall(const SolverNames& names, int flag, const char* call, const ErrorLog& log);

// M x = b for the constant mass matrix (n x n), factored once: identity (modal form),
// diagonal, sparse LDL^T, or sparse LU where LDL^T fails.
class MassSolver {
 public:
  void Factor(const SecondOrderSystem& sys);
  bool is_identity() const { return kind_ == Kind::kIdentity; }
  // a diagonal M other than I: Solve(SparseMatrix) scales row i by inv_diag()[i].
  bool is_diagonal() const { return kind_ == Kind::kDiagonal; }
  const Vector& inv_diag() const { return inv_diag_; }
  // x (n) = M^-1 b (n). no heap allocation, except on the LU fallback.
  void Solve(const Vector& b, Eigen::Ref<Vector> x) const;
  // M^-1 b for a sparse b (n x k).
  SparseMatrix Solve(const SparseMatrix& b) const;

 private:
  enum class Kind { kIdentity, kDiagonal, kLdlt, kLu };
  Kind kind_ = Kind::kIdentity;
  Vector inv_diag_;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  Eigen::SparseLU<SparseMatrix> lu_;
  mutable Vector work_;  // (n) for the LDL^T solve
};

// acc (n) = M^-1 (f(t, q, v) - C v - K q), the acceleration of eq. (1), f with the
// committed history (sys.HistorySize()), with f and rhs (n) as preallocated workspace;
// the evaluation of f is counted in force_evals. ThrowIfNotFinite(id, t, f).
void EvalAcceleration(const char* id, const SecondOrderSystem& sys, const MassSolver& mass,
                      double t, const Vector& q, const Vector& v, const Vector& history,
                      Vector& f, Vector& rhs, Vector& acc, int64_t& force_evals);

// throws StepFailure "<id>: the force f_i = ... N at t = ... s is not finite" when f (n)
// has a NaN or infinite entry. a callback that meets one fails the solve (the guard
// returns -1): told it is recoverable, the solver shrinks its step towards the time f
// breaks down at, without end (observed: no return after minutes with max_num_steps 1e8).
void ThrowIfNotFinite(const char* id, double t, const Vector& f);

// the options both adapters share, checked before anything is built.
struct CommonOptions {
  double rtol, atol, max_step_s;
  long max_num_steps;
  int max_order, order_cap;  // 0 = default, else 1..order_cap
  bool sparse;
};

// throws InputError "<solver>: options.<name> ..." for a bad option, a state whose
// sizes do not match sys, a grid step that is not positive, or sparse without the
// force Jacobian (naming the terms that have none).
void CheckSetup(const std::string& solver, const CommonOptions& options,
                const SecondOrderSystem& sys, const State& state);

// throws InputError "<solver>: state.h must be a positive grid step in s, got ..." unless
// h is positive and finite.
void CheckGridStep(const std::string& solver, double h);

// x with 10 significant digits, for messages.
std::string Num(double x);

// y (2n) = [q + q_lo; v + v_lo], the true state (the low parts only when present).
void LoadState(const State& state, int n, double* y);

// grid point k into the state: q, v, a (n), no low parts, state.n = k.
void StoreGridPoint(int64_t k, const Vector& q, const Vector& v, const Vector& a, State& state);

// the grid point an adapter last returned. its SUNDIALS memory sits at that point
// unless invalidated (a failure, or a step under way); when the state no longer matches
// it was changed from outside and the solver must be re-initialised from it.
class LastPoint {
 public:
  void Record(const State& state);
  void Invalidate() { valid_ = false; }
  bool Matches(const State& state) const;

 private:
  bool valid_ = false;
  int64_t n_ = 0;
  double t0_ = 0.0, h_ = 0.0;
  Vector q_, v_;
};

// fixed-step mode: every internal step is the grid step. the error weights are scaled by
// kFixedStepWeightScale, so the error test cannot fail; the minimum step is the grid
// step less kMinStepSlack (relative); a step is "of size h" within kStepHoldTolerance h
// plus kStepHoldUlps ulp of t, the round-off of a step that ends on a stop time t:
// (t - t_n) is exact only to a few ulp of t.
constexpr double kFixedStepWeightScale = 1e-100;
constexpr double kMinStepSlack = 1e-10;
constexpr double kStepHoldTolerance = 1e-12;
constexpr double kStepHoldUlps = 16.0;

// the fixed-step error weights (CVEwtFn, IDAEwtFn bodies): w_i = kFixedStepWeightScale /
// (rtol |y_i| + atol).
void FixedStepWeights(N_Vector y, N_Vector w, double rtol, double atol);

// fixed-step mode, after grid step k (time tout) was reached with `steps` internal steps,
// the last of size hlast: throws StepFailure "<TITLE> could not hold the fixed step h=...
// at t=...: it took ..." unless that was exactly one step of h (kStepHoldTolerance h +
// kStepHoldUlps ulp of tout).
void CheckStepHeld(const SolverNames& names, double h, double tout, int64_t k, long steps,
                   double hlast);

// the StepFailure for a negative flag from CVode / IDASolve, the solver at time tcur,
// while advancing to grid step k (time tout) from grid step `from` (where the state is
// left): "<TITLE> could not hold the fixed step h=... at t=...: " in fixed-step mode,
// "<id> failed at t=... s: " otherwise, then the flag name, the grid steps and
// SUNDIALS' last error.
[[noreturn]] void ThrowSolveFailure(const SolverNames& names, int flag, const ErrorLog& log,
                                    bool fixed_step, double h, double tcur, int64_t k, double tout,
                                    int64_t from);

// history (second_order_system.h): a system with history is advanced in the solver's
// one-step mode, and the history is committed after every internal step the solver
// accepts (and at every grid point, the stop time); within a step, retries included,
// every evaluation of f reads the history committed at its start. so the path of a
// hysteretic spring is resolved at the internal step, at most the grid spacing h (or
// max_step_s): a reversal inside an internal step of length h_i is seen at its end,
// which misplaces the plastic deformation by at most |d''| h_i^2 / 2.
// the committed history of an adapter: set from the state at each StepTo, written back
// at each grid point.
class HistoryCommit {
 public:
  void Load(const State& state) { history_ = state.history; }
  const Vector& history() const { return history_; }
  // after an accepted internal step ending at (t, y (2n)).
  void Commit(const SecondOrderSystem& sys, double t, const double* y, int n);
  void Store(State& state) const { state.history = history_; }

 private:
  Vector history_, q_, v_;
};

// an adapter's AdvanceTo after its own checks: re-initialises m from the state when it no
// longer sits at the last point returned (the grid step checked first), then m.StepTo
// grid point by grid point up to n_target; stats = m.Stats() after, also on a throw.
template <class Impl>
void AdvanceGrid(const std::string& solver, Impl& m, State& state, int64_t n_target,
                 IntegratorStats& stats) {
  if (!m.last.Matches(state)) {
    CheckGridStep(solver, state.h);
    m.Reinit(state);
  }
  try {
    for (int64_t k = state.n + 1; k <= n_target; ++k) m.StepTo(state, k);
  } catch (...) {
    stats = m.Stats();
    throw;
  }
  stats = m.Stats();
}

// base plus the counters of the current solver memory; force_evals replaces base's.
IntegratorStats AddStats(IntegratorStats base, long steps, long iterations, long jacobian_evals,
                         long rejected, int64_t force_evals);

// df/dq, df/dv (n x n) of the total force by forward differences of sys.Force, for
// systems whose force terms have no Jacobian, where SUNDIALS' own difference
// quotients cannot be used (fixed-step mode: they size the increment from the error
// weights, which that mode scales by 1e-100). the increment for x_j is
// sqrt(eps) max(|x_j|, atol / max(rtol, sqrt(eps))). 2n + 1 evaluations of f, counted in
// force_evals; the vectors are preallocated, the sparse results are not.
class DifferenceJacobian {
 public:
  void Resize(int n);
  void Evaluate(const SecondOrderSystem& sys, double t, const Vector& q, const Vector& v,
                const Vector& history, double rtol, double atol, SparseMatrix& dfdq,
                SparseMatrix& dfdv, int64_t& force_evals);

 private:
  Vector f0_, f1_, x_;
  Matrix dense_;
};

// the Newton solver on y; throws InternalError when SUNDIALS cannot create it.
NonlinearSolverPtr MakeNewton(N_Vector y, SUNContext ctx);

// a (nn x nn, nn = 2 n) and the direct linear solver on it: KLU on a CSC matrix when
// sparse (first sized for 2 nn entries plus those of M, C, K), else dense LU. throws
// InternalError when SUNDIALS cannot create them.
void MakeLinearSolver(bool sparse, const SecondOrderSystem& sys, sunindextype nn, N_Vector y,
                      SUNContext ctx, MatrixPtr& a, LinearSolverPtr& ls);

// t += scale b (entry (i, j) at (row0 + i, col0 + j)), column by column.
void AddBlock(const SparseMatrix& b, int row0, int col0, double scale, Triplets& t);

// a (N x N SUNDIALS dense matrix) = j (N x N).
void WriteDense(const SparseMatrix& j, SUNMatrix a);

// copies j (N x N) into a SUNDIALS CSC matrix on a pattern that only grows: the union
// of every j written so far and the full diagonal (explicit zeros included), so that
// SUNMatScaleAddI keeps the pattern and KLU can refactor on its symbolic analysis.
// Write() returns true when the pattern grew: KLU must then redo the analysis.
class GrowingPattern {
 public:
  bool Write(const SparseMatrix& j, SUNMatrix a);
  // the pattern written by the last Write (n x n, compressed, values 1).
  const SparseMatrix& pattern() const { return pattern_; }

 private:
  SparseMatrix pattern_;  // structure only
};

// the refill of an iteration matrix assembled from Eigen matrices (AddBlock's triplets,
// setFromTriplets, WriteJacobian) on an unchanged pattern, with the same sums in the same
// order, so the same bits, and no allocation:
//   SlotOf(m, r, c)          the slot of (r, c) in the compressed m, -1 when it has none;
//   MapTriplets(t, m, ...)   slot[k] = the slot of t[k] in m (compressed from t by
//                            setFromTriplets), first[k]: t[k] is its slot's first;
//   SumTriplets(t, ...)      values[slot[k]] = the sum of each slot's triplets in list
//                            order (the first assigned): setFromTriplets' duplicate sums;
//   SamePattern(a, b)        the rows and columns of a and b are the same;
//   MapTargets(...)          target[s] = the place of jac's slot s in the data of the
//                            linear solver's matrix (the CSC of pattern, or dense column
//                            major);
//   WriteValues(...)         what WriteJacobian writes for jac with the values `values`
//                            (of jac's slots) on the pattern of the last write: every
//                            other entry 0, each value added to 0.0.
//   SlotWriter               replays a triplet list in its order into the slots' values:
//                            Put(x) for the next triplet (its slot's first assigns, the
//                            others add), Block(b, scale) for each value of b in order.
class SlotWriter {
 public:
  SlotWriter(Vector& values, const std::vector<int>& slot, const std::vector<char>& first)
      : value_(values.data()), slot_(slot.data()), first_(first.data()) {}
  void Put(double x) {
    if (first_[k_])
      value_[slot_[k_]] = x;
    else
      value_[slot_[k_]] += x;
    ++k_;
  }
  void Block(const SparseMatrix& b, double scale) {
    for (int c = 0; c < b.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(b, c); it; ++it) Put(scale * it.value());
  }

 private:
  double* value_;
  const int* slot_;
  const char* first_;
  size_t k_ = 0;
};
//   RefillMaps               the above for one iteration matrix: Build after an assembly
//                            from the terms' triplets tq, tv (the matrices dfdq, dfdv and
//                            jac, from jac_triplets), Begin at each refill: the terms'
//                            values summed into dq, dv, a writer of jac's values.
int SlotOf(const SparseMatrix& m, int r, int c);
void MapTriplets(const Triplets& t, const SparseMatrix& m, std::vector<int>& slot,
                 std::vector<char>& first);
void SumTriplets(const Triplets& t, const std::vector<int>& slot, const std::vector<char>& first,
                 Vector& values);
bool SamePattern(const Triplets& a, const Triplets& b);
void MapTargets(bool sparse, const SparseMatrix& jac, const GrowingPattern& pattern,
                std::vector<int>& target);
void WriteValues(bool sparse, const GrowingPattern& pattern, const std::vector<int>& target,
                 const Vector& values, SUNMatrix a);

struct RefillMaps {
  bool ok = false;  // built, for the pattern of the last Build
  std::vector<int> q_slot, v_slot, j_slot, target;
  std::vector<char> q_first, v_first, j_first;
  Vector dq, dv, jv;  // the values of dfdq, dfdv, jac

  void Build(const Triplets& tq, const SparseMatrix& dfdq, const Triplets& tv,
             const SparseMatrix& dfdv, const Triplets& jac_triplets, const SparseMatrix& jac,
             bool sparse, const GrowingPattern& pattern) {
    MapTriplets(tq, dfdq, q_slot, q_first);
    MapTriplets(tv, dfdv, v_slot, v_first);
    MapTriplets(jac_triplets, jac, j_slot, j_first);
    dq.setZero(dfdq.nonZeros());
    dv.setZero(dfdv.nonZeros());
    jv.setZero(jac.nonZeros());
    MapTargets(sparse, jac, pattern, target);
    ok = true;
  }
  SlotWriter Begin(const Triplets& tq, const Triplets& tv) {
    SumTriplets(tq, q_slot, q_first, dq);
    SumTriplets(tv, v_slot, v_first, dv);
    return SlotWriter(jv, j_slot, j_first);
  }
};

// the iteration matrix jac into the linear solver's matrix a: dense, or CSC on the
// growing pattern, KLU redoing its symbolic analysis when the pattern grew (a contact
// closed; InternalError "<id>: SUNLinSol_KLUReInit failed" when it cannot).
void WriteJacobian(const SolverNames& names, bool sparse, const SparseMatrix& jac, SUNMatrix a,
                   GrowingPattern& pattern, SUNLinearSolver ls);

}  // namespace rq::sundials
