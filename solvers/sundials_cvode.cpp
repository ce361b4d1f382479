#include "solvers/sundials_cvode.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "solvers/sundials_common.h"

namespace rq {

namespace {

// error weights are scaled by this in fixed-step mode: the error test cannot fail.
constexpr double kFixedStepWeightScale = 1e-100;
// CVODE's default Newton convergence coefficient (CORTES).
constexpr double kNewtonCoefficient = 0.1;
// relative slack between the grid step and CVODE's minimum step in fixed-step mode.
constexpr double kMinStepSlack = 1e-10;
// "the step taken was h" in fixed-step mode: within 1e-12 h, plus the round-off of a
// step that ends on a stop time t, (t - t_n) is exact only to a few ulp of t.
constexpr double kStepHoldTolerance = 1e-12;
constexpr double kStepHoldUlps = 16.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

std::string FlagName(int flag) { return sundials::TakeFlagName(CVodeGetReturnFlagName(flag)); }

using sundials::Num;

}  // namespace

struct Cvode::Impl {
  explicit Impl(const CvodeOptions& o) : opt(o) {}

  CvodeOptions opt;
  const SecondOrderSystem* sys = nullptr;
  int n = 0;
  bool analytic_jacobian = false;  // every force term has its Jacobian
  // fixed-step mode without force Jacobians: df/dq, df/dv by our own differences
  bool own_differences = false;
  sundials::DifferenceJacobian differences;

  // what the callbacks and the error handler write to: outlives the CVODE memory
  sundials::CallbackGuard guard;
  sundials::ErrorLog log;
  // sundials objects: the context first (freed last), the CVODE memory last (freed first)
  sundials::Context ctx;
  sundials::VectorPtr y;
  sundials::MatrixPtr a;
  sundials::LinearSolverPtr ls;
  sundials::NonlinearSolverPtr nls;
  std::unique_ptr<void, CvodeMemDeleter> mem;

  sundials::MassSolver mass;

  // Jacobian: M^-1 K and M^-1 C once, the rest per evaluation
  SparseMatrix minv_k, minv_c, dfdq, dfdv, jac;
  Triplets jac_triplets;
  sundials::GrowingPattern pattern;

  // callback workspace (n), preallocated
  Vector q, v, f, rhs, acc;
  int64_t force_evals = 0;

  sundials::LastPoint last;  // the grid point CVODE's memory sits at

  IntegratorStats base;  // counters summed over earlier (re)initialisations

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data);
  static int Jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix j, void* data, N_Vector,
                 N_Vector, N_Vector);
  static int FixedStepWeights(N_Vector y, N_Vector w, void* data);

  // ydot (2n) = (2) at (t, y (2n)).
  void EvalRhs(double t, const double* y, double* ydot);
  // acc (n) = M^-1 (f - C v - K q) at (t, q, v) (the members q, v).
  void EvalAcceleration(double t);
  void EvalJacobian(double t, const double* y, SUNMatrix j);

  void Create(double t0, const State& state);
  void Reinit(const State& state);
  void ApplyStepLimits(double h);
  void Check(int flag, const char* call) const;
  IntegratorStats Stats() const;
  void StepTo(State& state, int64_t k);
};

int Cvode::Impl::Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* self = static_cast<Impl*>(data);
  return self->guard.Run(
      [&] { self->EvalRhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

int Cvode::Impl::Jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix j, void* data, N_Vector,
                     N_Vector, N_Vector) {
  auto* self = static_cast<Impl*>(data);
  return self->guard.Run([&] { self->EvalJacobian(t, N_VGetArrayPointer(y), j); });
}

int Cvode::Impl::FixedStepWeights(N_Vector y, N_Vector w, void* data) {
  auto* self = static_cast<Impl*>(data);
  const sunindextype len = N_VGetLength(y);
  const double* yd = N_VGetArrayPointer(y);
  double* wd = N_VGetArrayPointer(w);
  for (sunindextype i = 0; i < len; ++i)
    wd[i] = kFixedStepWeightScale / (self->opt.rtol * std::abs(yd[i]) + self->opt.atol);
  return 0;
}

void Cvode::Impl::EvalRhs(double t, const double* yd, double* ydot) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  EvalAcceleration(t);
  Eigen::Map<Vector>(ydot, n) = v;
  Eigen::Map<Vector>(ydot + n, n) = acc;
}

void Cvode::Impl::EvalAcceleration(double t) {
  sys->Force(t, q, v, f);
  ++force_evals;
  rhs = f;
  rhs.noalias() -= sys->damping() * v;
  rhs.noalias() -= sys->stiffness() * q;
  mass.Solve(rhs, acc);
}

void Cvode::Impl::EvalJacobian(double t, const double* yd, SUNMatrix j) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  if (own_differences)
    differences.Evaluate(*sys, t, q, v, opt.rtol, opt.atol, dfdq, dfdv, force_evals);
  else
    sys->ForceJacobian(t, q, v, dfdq, dfdv);
  // J = [0, I; M^-1 (df/dq - K), M^-1 (df/dv - C)], the full diagonal kept structural
  jac_triplets.clear();
  for (int i = 0; i < 2 * n; ++i) jac_triplets.emplace_back(i, i, 0.0);
  for (int i = 0; i < n; ++i) jac_triplets.emplace_back(i, n + i, 1.0);
  auto add = [&](const SparseMatrix& b, int col0, double sign) {
    for (int c = 0; c < b.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(b, c); it; ++it)
        jac_triplets.emplace_back(n + it.row(), col0 + it.col(), sign * it.value());
  };
  add(minv_k, 0, -1.0);
  add(minv_c, n, -1.0);
  if (dfdq.nonZeros() > 0) add(mass.Solve(dfdq), 0, 1.0);
  if (dfdv.nonZeros() > 0) add(mass.Solve(dfdv), n, 1.0);
  jac.resize(2 * n, 2 * n);
  jac.setFromTriplets(jac_triplets.begin(), jac_triplets.end());
  if (!opt.sparse) {
    sundials::WriteDense(jac, j);
    return;
  }
  if (pattern.Write(jac, j)) {
    // new structural entries (a contact closed): KLU redoes its symbolic analysis
    if (SUNLinSol_KLUReInit(ls.get(), j, SUNSparseMatrix_NNZ(j), SUNKLU_REINIT_PARTIAL) != 0)
      throw InternalError("cvode: SUNLinSol_KLUReInit failed");
  }
}

void Cvode::Impl::Check(int flag, const char* call) const {
  if (flag < 0)
    throw InternalError(std::string("cvode: ") + call + " returned " + FlagName(flag) +
                        (log.last_error().empty() ? "" : ": " + log.last_error()));
}

void Cvode::Impl::ApplyStepLimits(double h) {
  if (opt.fixed_step) {
    // order matters: CVODE rejects hmin > hmax at every call
    Check(CVodeSetMinStep(mem.get(), 0.0), "CVodeSetMinStep");
    Check(CVodeSetMaxStep(mem.get(), h), "CVodeSetMaxStep");
    Check(CVodeSetMinStep(mem.get(), h * (1.0 - kMinStepSlack)), "CVodeSetMinStep");
    Check(CVodeSetInitStep(mem.get(), h), "CVodeSetInitStep");
  } else if (opt.max_step_s > 0.0) {
    Check(CVodeSetMaxStep(mem.get(), opt.max_step_s), "CVodeSetMaxStep");
  }
}

void Cvode::Impl::Create(double t0, const State& state) {
  const sunindextype nn = 2 * n;
  y = sundials::MakeVector(nn, ctx.get());
  sundials::LoadState(state, n, N_VGetArrayPointer(y.get()));
  mem.reset(CVodeCreate(opt.adams ? CV_ADAMS : CV_BDF, ctx.get()));
  if (!mem) throw InternalError("CVodeCreate failed");
  Check(CVodeSetErrHandlerFn(mem.get(), &sundials::ErrorLog::Handler, &log),
        "CVodeSetErrHandlerFn");
  Check(CVodeInit(mem.get(), &Impl::Rhs, t0, y.get()), "CVodeInit");
  Check(CVodeSetUserData(mem.get(), this), "CVodeSetUserData");
  if (opt.fixed_step) {
    Check(CVodeWFtolerances(mem.get(), &Impl::FixedStepWeights), "CVodeWFtolerances");
    Check(CVodeSetNonlinConvCoef(mem.get(), kNewtonCoefficient * kFixedStepWeightScale),
          "CVodeSetNonlinConvCoef");
  } else {
    Check(CVodeSStolerances(mem.get(), opt.rtol, opt.atol), "CVodeSStolerances");
  }
  nls.reset(SUNNonlinSol_Newton(y.get(), ctx.get()));
  if (!nls) throw InternalError("SUNNonlinSol_Newton failed");
  Check(CVodeSetNonlinearSolver(mem.get(), nls.get()), "CVodeSetNonlinearSolver");
  if (opt.sparse) {
    const SparseMatrix& m = sys->mass();
    const sunindextype nnz_guess =
        2 * nn + sys->stiffness().nonZeros() + sys->damping().nonZeros() + m.nonZeros();
    a.reset(SUNSparseMatrix(nn, nn, nnz_guess, CSC_MAT, ctx.get()));
    if (!a) throw InternalError("SUNSparseMatrix failed");
    ls.reset(SUNLinSol_KLU(y.get(), a.get(), ctx.get()));
    if (!ls) throw InternalError("SUNLinSol_KLU failed");
  } else {
    a.reset(SUNDenseMatrix(nn, nn, ctx.get()));
    if (!a) throw InternalError("SUNDenseMatrix failed");
    ls.reset(SUNLinSol_Dense(y.get(), a.get(), ctx.get()));
    if (!ls) throw InternalError("SUNLinSol_Dense failed");
  }
  Check(CVodeSetLinearSolver(mem.get(), ls.get(), a.get()), "CVodeSetLinearSolver");
  if (analytic_jacobian || own_differences)
    Check(CVodeSetJacFn(mem.get(), &Impl::Jac), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(mem.get(), opt.max_num_steps), "CVodeSetMaxNumSteps");
  if (opt.max_order > 0) Check(CVodeSetMaxOrd(mem.get(), opt.max_order), "CVodeSetMaxOrd");
  ApplyStepLimits(state.h);
}

void Cvode::Impl::Reinit(const State& state) {
  base = Stats();
  sundials::LoadState(state, n, N_VGetArrayPointer(y.get()));
  Check(CVodeReInit(mem.get(), state.time(), y.get()), "CVodeReInit");
  ApplyStepLimits(state.h);
}

IntegratorStats Cvode::Impl::Stats() const {
  IntegratorStats s = base;
  long nst = 0, nni = 0, nje = 0, netf = 0;
  if (mem) {
    CVodeGetNumSteps(mem.get(), &nst);
    CVodeGetNumNonlinSolvIters(mem.get(), &nni);
    CVodeGetNumJacEvals(mem.get(), &nje);
    CVodeGetNumErrTestFails(mem.get(), &netf);
  }
  s.steps += nst;
  s.iterations += nni;
  s.jacobian_evals += nje;
  s.rejected += netf;
  s.force_evals = force_evals;
  return s;
}

void Cvode::Impl::StepTo(State& state, int64_t k) {
  const double tout = state.TimeAt(k);
  long nst_before = 0;
  CVodeGetNumSteps(mem.get(), &nst_before);
  last.Invalidate();  // until this grid point is reached and written
  log.Clear();
  Check(CVodeSetStopTime(mem.get(), tout), "CVodeSetStopTime");
  sunrealtype tret = state.time();
  const int flag = CVode(mem.get(), tout, y.get(), &tret, CV_NORMAL);
  guard.RethrowIfFailed();
  if (flag < 0) {
    sunrealtype tcur = tret;
    CVodeGetCurrentTime(mem.get(), &tcur);
    std::ostringstream os;
    if (opt.fixed_step)
      os << "CVODE could not hold the fixed step h=" << Num(state.h) << " at t=" << Num(tcur)
         << ": ";
    else
      os << "cvode failed at t=" << Num(tcur) << " s: ";
    os << FlagName(flag) << " while advancing to grid step " << k << " (t=" << Num(tout)
       << " s); state left at grid step " << state.n;
    if (!log.last_error().empty()) os << ": " << log.last_error();
    throw StepFailure(os.str(), tcur, k);
  }
  if (opt.fixed_step) {
    long nst_after = 0;
    sunrealtype hlast = 0.0;
    CVodeGetNumSteps(mem.get(), &nst_after);
    CVodeGetLastStep(mem.get(), &hlast);
    if (nst_after - nst_before != 1 ||
        std::abs(hlast - state.h) >
            kStepHoldTolerance * state.h + kStepHoldUlps * kEps * std::abs(tout)) {
      std::ostringstream os;
      os << "CVODE could not hold the fixed step h=" << Num(state.h) << " at t=" << Num(tout)
         << ": it took " << (nst_after - nst_before) << " internal steps to reach grid step " << k
         << ", the last of size " << Num(hlast) << " s";
      throw StepFailure(os.str(), tout, k);
    }
  }
  // the acceleration from (2) at the grid point, then the state
  const auto yv = sundials::View(y.get());
  q = yv.head(n);
  v = yv.tail(n);
  EvalAcceleration(tout);
  state.q = q;
  state.v = v;
  state.a = acc;
  state.q_lo.resize(0);
  state.v_lo.resize(0);
  state.n = k;
  last.Record(state);
}

Cvode::Cvode(CvodeOptions options) : options_(options) {}

Cvode::~Cvode() = default;

void Cvode::Initialize(const SecondOrderSystem& sys, State& state) {
  const CvodeOptions& o = options_;
  const int n = sys.size();
  sundials::CheckSetup(
      "cvode",
      {o.rtol, o.atol, o.max_step_s, o.max_num_steps, o.max_order, o.adams ? 12 : 5, o.sparse}, sys,
      state);
  const bool analytic = sys.HasForceJacobian();

  impl_ = std::make_unique<Impl>(o);
  Impl& m = *impl_;
  m.sys = &sys;
  m.n = n;
  m.analytic_jacobian = analytic;
  m.own_differences = o.fixed_step && !analytic;
  if (m.own_differences) m.differences.Resize(n);
  m.mass.Factor(sys);
  if (m.analytic_jacobian || m.own_differences) {
    m.minv_k = m.mass.Solve(sys.stiffness());
    m.minv_c = m.mass.Solve(sys.damping());
  }
  for (Vector* w : {&m.q, &m.v, &m.f, &m.rhs, &m.acc}) w->setZero(n);

  m.Create(state.time(), state);
  // consistent acceleration at t0
  const auto y0 = sundials::View(m.y.get());
  m.q = y0.head(n);
  m.v = y0.tail(n);
  m.EvalAcceleration(state.time());
  state.a = m.acc;
  m.last.Record(state);
  stats_ = m.Stats();
}

void Cvode::AdvanceTo(State& state, int64_t n_target) {
  RQ_VERIFY(impl_ != nullptr, "cvode: AdvanceTo called before Initialize");
  RQ_VERIFY(n_target >= state.n,
            "cvode: AdvanceTo target " << n_target << " is behind the state at " << state.n);
  Impl& m = *impl_;
  if (n_target == state.n) return;
  RQ_VERIFY(state.q.size() == m.n && state.v.size() == m.n,
            "cvode: state has " << state.q.size() << " dof, the system " << m.n);
  if (!m.last.Matches(state)) {
    if (!(state.h > 0.0) || !std::isfinite(state.h))
      throw InputError("cvode: state.h must be a positive grid step in s, got " + Num(state.h));
    m.Reinit(state);
  }
  try {
    for (int64_t k = state.n + 1; k <= n_target; ++k) m.StepTo(state, k);
  } catch (...) {
    stats_ = m.Stats();
    throw;
  }
  stats_ = m.Stats();
}

}  // namespace rq
