#include "solvers/sundials_ida.h"

#include <ida/ida.h>
#include <ida/ida_ls.h>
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
// IDA's default Newton convergence coefficient (epcon).
constexpr double kNewtonCoefficient = 0.33;
// relative slack between the grid step and IDA's minimum step in fixed-step mode.
constexpr double kMinStepSlack = 1e-10;
// "the step taken was h" in fixed-step mode: within 1e-12 h, plus the round-off of a
// step that ends on a stop time t, (t - t_n) is exact only to a few ulp of t.
constexpr double kStepHoldTolerance = 1e-12;
constexpr double kStepHoldUlps = 16.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct IdaMemDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};

std::string FlagName(int flag) { return sundials::TakeFlagName(IDAGetReturnFlagName(flag)); }

using sundials::Num;

}  // namespace

struct Ida::Impl {
  explicit Impl(const IdaOptions& o) : opt(o) {}

  IdaOptions opt;
  const SecondOrderSystem* sys = nullptr;
  int n = 0;
  bool analytic_jacobian = false;  // every force term has its Jacobian
  // fixed-step mode without force Jacobians: df/dq, df/dv by our own differences
  bool own_differences = false;
  sundials::DifferenceJacobian differences;

  // what the callbacks and the error handler write to: outlives the IDA memory
  sundials::CallbackGuard guard;
  sundials::ErrorLog log;
  // sundials objects: the context first (freed last), the IDA memory last (freed first)
  sundials::Context ctx;
  sundials::VectorPtr yy, yp;
  sundials::MatrixPtr a;
  sundials::LinearSolverPtr ls;
  sundials::NonlinearSolverPtr nls;
  std::unique_ptr<void, IdaMemDeleter> mem;

  sundials::MassSolver mass;

  // iteration matrix (3), rebuilt per evaluation
  SparseMatrix dfdq, dfdv, jac;
  Triplets jac_triplets;
  sundials::GrowingPattern pattern;

  // callback workspace (n), preallocated
  Vector q, v, f, rhs, acc;
  int64_t force_evals = 0;

  sundials::LastPoint last;  // the grid point IDA's memory sits at
  IntegratorStats base;      // counters summed over earlier (re)initialisations

  static int Residual(sunrealtype t, N_Vector y, N_Vector ydot, N_Vector r, void* data);
  static int Jac(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r, SUNMatrix j,
                 void* data, N_Vector, N_Vector, N_Vector);
  static int FixedStepWeights(N_Vector y, N_Vector w, void* data);

  // r (2n) = (2) at (t, y (2n), yp (2n)).
  void EvalResidual(double t, const double* y, const double* yp, double* r);
  // acc (n) = M^-1 (f - C v - K q) at (t, q, v) (the members q, v).
  void EvalAcceleration(double t);
  void EvalJacobian(double t, double cj, const double* y, SUNMatrix j);

  // yy = [q; v] from the state, yp = [v; a] consistent with it.
  void LoadState(const State& state);
  void Create(const State& state);
  void Reinit(const State& state);
  void ApplyStepLimits(double h);
  void Check(int flag, const char* call) const;
  IntegratorStats Stats() const;
  void StepTo(State& state, int64_t k);
};

int Ida::Impl::Residual(sunrealtype t, N_Vector y, N_Vector ydot, N_Vector r, void* data) {
  auto* self = static_cast<Impl*>(data);
  return self->guard.Run([&] {
    self->EvalResidual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), N_VGetArrayPointer(r));
  });
}

int Ida::Impl::Jac(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector, N_Vector, SUNMatrix j,
                   void* data, N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<Impl*>(data);
  return self->guard.Run([&] { self->EvalJacobian(t, cj, N_VGetArrayPointer(y), j); });
}

int Ida::Impl::FixedStepWeights(N_Vector y, N_Vector w, void* data) {
  auto* self = static_cast<Impl*>(data);
  const sunindextype len = N_VGetLength(y);
  const double* yd = N_VGetArrayPointer(y);
  double* wd = N_VGetArrayPointer(w);
  for (sunindextype i = 0; i < len; ++i)
    wd[i] = kFixedStepWeightScale / (self->opt.rtol * std::abs(yd[i]) + self->opt.atol);
  return 0;
}

void Ida::Impl::EvalResidual(double t, const double* yd, const double* ypd, double* r) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  sys->Force(t, q, v, f);
  ++force_evals;
  const Eigen::Map<const Vector> qdot(ypd, n), vdot(ypd + n, n);
  Eigen::Map<Vector> r1(r, n), r2(r + n, n);
  r1 = qdot - v;
  if (mass.is_identity())
    r2 = vdot;
  else
    r2.noalias() = sys->mass() * vdot;
  r2.noalias() += sys->damping() * v;
  r2.noalias() += sys->stiffness() * q;
  r2 -= f;
}

void Ida::Impl::EvalAcceleration(double t) {
  sys->Force(t, q, v, f);
  ++force_evals;
  rhs = f;
  rhs.noalias() -= sys->damping() * v;
  rhs.noalias() -= sys->stiffness() * q;
  mass.Solve(rhs, acc);
}

void Ida::Impl::EvalJacobian(double t, double cj, const double* yd, SUNMatrix j) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  if (own_differences)
    differences.Evaluate(*sys, t, q, v, opt.rtol, opt.atol, dfdq, dfdv, force_evals);
  else
    sys->ForceJacobian(t, q, v, dfdq, dfdv);
  // (3): [c_j I, -I; K - df/dq, C - df/dv + c_j M], the full diagonal structural
  jac_triplets.clear();
  for (int i = 0; i < n; ++i) {
    jac_triplets.emplace_back(i, i, cj);
    jac_triplets.emplace_back(i, n + i, -1.0);
    jac_triplets.emplace_back(n + i, n + i, 0.0);
  }
  auto add = [&](const SparseMatrix& b, int col0, double scale) {
    for (int c = 0; c < b.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(b, c); it; ++it)
        jac_triplets.emplace_back(n + it.row(), col0 + it.col(), scale * it.value());
  };
  add(sys->stiffness(), 0, 1.0);
  add(dfdq, 0, -1.0);
  add(sys->damping(), n, 1.0);
  add(dfdv, n, -1.0);
  add(sys->mass(), n, cj);
  jac.resize(2 * n, 2 * n);
  jac.setFromTriplets(jac_triplets.begin(), jac_triplets.end());
  if (!opt.sparse) {
    sundials::WriteDense(jac, j);
    return;
  }
  if (pattern.Write(jac, j)) {
    // new structural entries (a contact closed): KLU redoes its symbolic analysis
    if (SUNLinSol_KLUReInit(ls.get(), j, SUNSparseMatrix_NNZ(j), SUNKLU_REINIT_PARTIAL) != 0)
      throw InternalError("ida: SUNLinSol_KLUReInit failed");
  }
}

void Ida::Impl::Check(int flag, const char* call) const {
  if (flag < 0)
    throw InternalError(std::string("ida: ") + call + " returned " + FlagName(flag) +
                        (log.last_error().empty() ? "" : ": " + log.last_error()));
}

void Ida::Impl::LoadState(const State& state) {
  double* y = N_VGetArrayPointer(yy.get());
  sundials::LoadState(state, n, y);
  q = Eigen::Map<const Vector>(y, n);
  v = Eigen::Map<const Vector>(y + n, n);
  EvalAcceleration(state.time());
  auto ypv = sundials::View(yp.get());
  ypv.head(n) = v;
  ypv.tail(n) = acc;
}

void Ida::Impl::ApplyStepLimits(double h) {
  if (opt.fixed_step) {
    // order matters: IDA rejects hmin > hmax at every call
    Check(IDASetMinStep(mem.get(), 0.0), "IDASetMinStep");
    Check(IDASetMaxStep(mem.get(), h), "IDASetMaxStep");
    Check(IDASetMinStep(mem.get(), h * (1.0 - kMinStepSlack)), "IDASetMinStep");
    Check(IDASetInitStep(mem.get(), h), "IDASetInitStep");
  } else if (opt.max_step_s > 0.0) {
    Check(IDASetMaxStep(mem.get(), opt.max_step_s), "IDASetMaxStep");
  }
}

void Ida::Impl::Create(const State& state) {
  const sunindextype nn = 2 * n;
  yy = sundials::MakeVector(nn, ctx.get());
  yp = sundials::MakeVector(nn, ctx.get());
  LoadState(state);
  mem.reset(IDACreate(ctx.get()));
  if (!mem) throw InternalError("IDACreate failed");
  Check(IDASetErrHandlerFn(mem.get(), &sundials::ErrorLog::Handler, &log), "IDASetErrHandlerFn");
  Check(IDAInit(mem.get(), &Impl::Residual, state.time(), yy.get(), yp.get()), "IDAInit");
  Check(IDASetUserData(mem.get(), this), "IDASetUserData");
  if (opt.fixed_step) {
    Check(IDAWFtolerances(mem.get(), &Impl::FixedStepWeights), "IDAWFtolerances");
    Check(IDASetNonlinConvCoef(mem.get(), kNewtonCoefficient * kFixedStepWeightScale),
          "IDASetNonlinConvCoef");
  } else {
    Check(IDASStolerances(mem.get(), opt.rtol, opt.atol), "IDASStolerances");
  }
  nls.reset(SUNNonlinSol_Newton(yy.get(), ctx.get()));
  if (!nls) throw InternalError("SUNNonlinSol_Newton failed");
  Check(IDASetNonlinearSolver(mem.get(), nls.get()), "IDASetNonlinearSolver");
  if (opt.sparse) {
    const sunindextype nnz_guess =
        2 * nn + sys->stiffness().nonZeros() + sys->damping().nonZeros() + sys->mass().nonZeros();
    a.reset(SUNSparseMatrix(nn, nn, nnz_guess, CSC_MAT, ctx.get()));
    if (!a) throw InternalError("SUNSparseMatrix failed");
    ls.reset(SUNLinSol_KLU(yy.get(), a.get(), ctx.get()));
    if (!ls) throw InternalError("SUNLinSol_KLU failed");
  } else {
    a.reset(SUNDenseMatrix(nn, nn, ctx.get()));
    if (!a) throw InternalError("SUNDenseMatrix failed");
    ls.reset(SUNLinSol_Dense(yy.get(), a.get(), ctx.get()));
    if (!ls) throw InternalError("SUNLinSol_Dense failed");
  }
  Check(IDASetLinearSolver(mem.get(), ls.get(), a.get()), "IDASetLinearSolver");
  if (analytic_jacobian || own_differences)
    Check(IDASetJacFn(mem.get(), &Impl::Jac), "IDASetJacFn");
  Check(IDASetMaxNumSteps(mem.get(), opt.max_num_steps), "IDASetMaxNumSteps");
  if (opt.max_order > 0) Check(IDASetMaxOrd(mem.get(), opt.max_order), "IDASetMaxOrd");
  ApplyStepLimits(state.h);
}

void Ida::Impl::Reinit(const State& state) {
  base = Stats();
  LoadState(state);
  Check(IDAReInit(mem.get(), state.time(), yy.get(), yp.get()), "IDAReInit");
  ApplyStepLimits(state.h);
}

IntegratorStats Ida::Impl::Stats() const {
  IntegratorStats s = base;
  long nst = 0, nni = 0, nje = 0, netf = 0;
  if (mem) {
    IDAGetNumSteps(mem.get(), &nst);
    IDAGetNumNonlinSolvIters(mem.get(), &nni);
    IDAGetNumJacEvals(mem.get(), &nje);
    IDAGetNumErrTestFails(mem.get(), &netf);
  }
  s.steps += nst;
  s.iterations += nni;
  s.jacobian_evals += nje;
  s.rejected += netf;
  s.force_evals = force_evals;
  return s;
}

void Ida::Impl::StepTo(State& state, int64_t k) {
  const double tout = state.TimeAt(k);
  long nst_before = 0;
  IDAGetNumSteps(mem.get(), &nst_before);
  last.Invalidate();  // until this grid point is reached and written
  log.Clear();
  Check(IDASetStopTime(mem.get(), tout), "IDASetStopTime");
  sunrealtype tret = state.time();
  const int flag = IDASolve(mem.get(), tout, &tret, yy.get(), yp.get(), IDA_NORMAL);
  guard.RethrowIfFailed();
  if (flag < 0) {
    sunrealtype tcur = tret;
    IDAGetCurrentTime(mem.get(), &tcur);
    std::ostringstream os;
    if (opt.fixed_step)
      os << "IDA could not hold the fixed step h=" << Num(state.h) << " at t=" << Num(tcur) << ": ";
    else
      os << "ida failed at t=" << Num(tcur) << " s: ";
    os << FlagName(flag) << " while advancing to grid step " << k << " (t=" << Num(tout)
       << " s); state left at grid step " << state.n;
    if (!log.last_error().empty()) os << ": " << log.last_error();
    throw StepFailure(os.str(), tcur, k);
  }
  if (opt.fixed_step) {
    long nst_after = 0;
    sunrealtype hlast = 0.0;
    IDAGetNumSteps(mem.get(), &nst_after);
    IDAGetLastStep(mem.get(), &hlast);
    if (nst_after - nst_before != 1 ||
        std::abs(hlast - state.h) >
            kStepHoldTolerance * state.h + kStepHoldUlps * kEps * std::abs(tout)) {
      std::ostringstream os;
      os << "IDA could not hold the fixed step h=" << Num(state.h) << " at t=" << Num(tout)
         << ": it took " << (nst_after - nst_before) << " internal steps to reach grid step " << k
         << ", the last of size " << Num(hlast) << " s";
      throw StepFailure(os.str(), tout, k);
    }
  }
  // the acceleration from (1) at the grid point, then the state
  const auto yv = sundials::View(yy.get());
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

Ida::Ida(IdaOptions options) : options_(options) {}

Ida::~Ida() = default;

void Ida::Initialize(const SecondOrderSystem& sys, State& state) {
  const IdaOptions& o = options_;
  const int n = sys.size();
  sundials::CheckSetup(
      "ida", {o.rtol, o.atol, o.max_step_s, o.max_num_steps, o.max_order, 5, o.sparse}, sys, state);

  impl_ = std::make_unique<Impl>(o);
  Impl& m = *impl_;
  m.sys = &sys;
  m.n = n;
  m.analytic_jacobian = sys.HasForceJacobian();
  m.own_differences = o.fixed_step && !m.analytic_jacobian;
  if (m.own_differences) m.differences.Resize(n);
  m.mass.Factor(sys);
  for (Vector* w : {&m.q, &m.v, &m.f, &m.rhs, &m.acc}) w->setZero(n);

  m.Create(state);  // computes the consistent acceleration at t0
  state.a = m.acc;
  m.last.Record(state);
  stats_ = m.Stats();
}

void Ida::AdvanceTo(State& state, int64_t n_target) {
  RQ_VERIFY(impl_ != nullptr, "ida: AdvanceTo called before Initialize");
  RQ_VERIFY(n_target >= state.n,
            "ida: AdvanceTo target " << n_target << " is behind the state at " << state.n);
  Impl& m = *impl_;
  if (n_target == state.n) return;
  RQ_VERIFY(state.q.size() == m.n && state.v.size() == m.n,
            "ida: state has " << state.q.size() << " dof, the system " << m.n);
  if (!m.last.Matches(state)) {
    if (!(state.h > 0.0) || !std::isfinite(state.h))
      throw InputError("ida: state.h must be a positive grid step in s, got " + Num(state.h));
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
