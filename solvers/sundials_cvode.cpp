#include "solvers/sundials_cvode.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>

#include <vector>

#include "solvers/sundials_common.h"

namespace rq {

namespace {

// CVODE's default Newton convergence coefficient (CORTES).
constexpr double kCvodeNewtonCoefficient = 0.1;

// how the messages name this adapter
const sundials::SolverNames kCvodeNames{"cvode", "CVODE", &CVodeGetReturnFlagName};

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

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

  // Jacobian: M^-1 K and M^-1 C once, the rest per evaluation: assembled from Eigen
  // matrices when the pattern of the terms' triplets changes (and for our own differences
  // or a mass matrix that is not diagonal), otherwise refilled in place (Refill)
  SparseMatrix minv_k, minv_c, dfdq, dfdv, jac;
  Triplets jac_triplets;
  sundials::GrowingPattern pattern;
  // the refill for the pattern of the triplets ptq, ptv (rows and columns): as in IDA
  sundials::RefillMaps refill;
  Triplets tq, tv, ptq, ptv;

  // callback workspace (n), preallocated
  Vector q, v, f, rhs, acc;
  int64_t force_evals = 0;

  sundials::HistoryCommit hist;  // the history committed at the solver's current step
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
  // the Jacobian from dfdq, dfdv into j: the triplets of every block, jac, then the copy.
  void Assemble(SUNMatrix j);
  // after Assemble from the terms' triplets tq, tv: the maps of Refill for their pattern.
  void BuildRefill();
  // the Jacobian into j for triplets tq, tv of the pattern of the last BuildRefill, with
  // the same sums in the same order as Assemble (M diagonal: M^-1 df/dq keeps df/dq's
  // pattern, each value scaled as MassSolver::Solve does): the same bits, no allocation.
  void Refill(SUNMatrix j);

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
  sundials::FixedStepWeights(y, w, self->opt.rtol, self->opt.atol);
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
  sundials::EvalAcceleration(kCvodeNames.id, *sys, mass, t, q, v, hist.history(), f, rhs, acc,
                             force_evals);
}

void Cvode::Impl::EvalJacobian(double t, const double* yd, SUNMatrix j) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  if (own_differences) {
    differences.Evaluate(*sys, t, q, v, hist.history(), opt.rtol, opt.atol, dfdq, dfdv,
                         force_evals);
    Assemble(j);
    return;
  }
  // SecondOrderSystem::ForceJacobian's triplets, into lists that keep their capacity
  tq.clear();
  tv.clear();
  sys->AddJacobianTriplets(t, q, v, hist.history(), tq, tv);
  const bool diagonal_mass = mass.is_identity() || mass.is_diagonal();
  if (diagonal_mass && refill.ok && sundials::SamePattern(tq, ptq) &&
      sundials::SamePattern(tv, ptv)) {
    Refill(j);
    return;
  }
  dfdq.resize(n, n);
  dfdv.resize(n, n);
  dfdq.setFromTriplets(tq.begin(), tq.end());
  dfdv.setFromTriplets(tv.begin(), tv.end());
  Assemble(j);
  if (diagonal_mass) {
    BuildRefill();
    ptq = tq;
    ptv = tv;
  }
}

void Cvode::Impl::Assemble(SUNMatrix j) {
  // J = [0, I; M^-1 (df/dq - K), M^-1 (df/dv - C)], the full diagonal kept structural
  jac_triplets.clear();
  for (int i = 0; i < 2 * n; ++i) jac_triplets.emplace_back(i, i, 0.0);
  for (int i = 0; i < n; ++i) jac_triplets.emplace_back(i, n + i, 1.0);
  sundials::AddBlock(minv_k, n, 0, -1.0, jac_triplets);
  sundials::AddBlock(minv_c, n, n, -1.0, jac_triplets);
  if (dfdq.nonZeros() > 0) sundials::AddBlock(mass.Solve(dfdq), n, 0, 1.0, jac_triplets);
  if (dfdv.nonZeros() > 0) sundials::AddBlock(mass.Solve(dfdv), n, n, 1.0, jac_triplets);
  jac.resize(2 * n, 2 * n);
  jac.setFromTriplets(jac_triplets.begin(), jac_triplets.end());
  sundials::WriteJacobian(kCvodeNames, opt.sparse, jac, j, pattern, ls.get());
}

void Cvode::Impl::BuildRefill() {
  refill.Build(tq, dfdq, tv, dfdv, jac_triplets, jac, opt.sparse, pattern);
}

void Cvode::Impl::Refill(SUNMatrix j) {
  // Assemble's list of triplets, in its order
  sundials::SlotWriter w = refill.Begin(tq, tv);
  const Vector &dq = refill.dq, &dv = refill.dv;
  const auto put = [&w](double x) { w.Put(x); };
  const auto block = [&w](const SparseMatrix& b, double scale) { w.Block(b, scale); };
  // M^-1 d (d = df/dq or df/dv on its pattern): MassSolver::Solve's identity copy, or its
  // diagonal product (each value times inv_diag of its row)
  const auto scaled = [&](const SparseMatrix& d, const Vector& values) {
    if (mass.is_identity()) {
      for (Eigen::Index i = 0; i < values.size(); ++i) put(1.0 * values[i]);
      return;
    }
    const int* row = d.innerIndexPtr();
    const double* inv = mass.inv_diag().data();
    for (Eigen::Index i = 0; i < values.size(); ++i) put(1.0 * (values[i] * inv[row[i]]));
  };
  for (int i = 0; i < 2 * n; ++i) put(0.0);
  for (int i = 0; i < n; ++i) put(1.0);
  block(minv_k, -1.0);
  block(minv_c, -1.0);
  if (dq.size() > 0) scaled(dfdq, dq);
  if (dv.size() > 0) scaled(dfdv, dv);
  sundials::WriteValues(opt.sparse, pattern, refill.target, refill.jv, j);
}

void Cvode::Impl::Check(int flag, const char* call) const {
  sundials::CheckCall(kCvodeNames, flag, call, log);
}

void Cvode::Impl::ApplyStepLimits(double h) {
  if (opt.fixed_step) {
    // order matters: CVODE rejects hmin > hmax at every call
    Check(CVodeSetMinStep(mem.get(), 0.0), "CVodeSetMinStep");
    Check(CVodeSetMaxStep(mem.get(), h), "CVodeSetMaxStep");
    Check(CVodeSetMinStep(mem.get(), h * (1.0 - sundials::kMinStepSlack)), "CVodeSetMinStep");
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
    Check(CVodeSetNonlinConvCoef(mem.get(), kCvodeNewtonCoefficient * sundials::kFixedStepWeightScale),
          "CVodeSetNonlinConvCoef");
  } else {
    Check(CVodeSStolerances(mem.get(), opt.rtol, opt.atol), "CVodeSStolerances");
  }
  nls = sundials::MakeNewton(y.get(), ctx.get());
  Check(CVodeSetNonlinearSolver(mem.get(), nls.get()), "CVodeSetNonlinearSolver");
  sundials::MakeLinearSolver(opt.sparse, *sys, nn, y.get(), ctx.get(), a, ls);
  Check(CVodeSetLinearSolver(mem.get(), ls.get(), a.get()), "CVodeSetLinearSolver");
  if (analytic_jacobian || own_differences)
    Check(CVodeSetJacFn(mem.get(), &Impl::Jac), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(mem.get(), opt.max_num_steps), "CVodeSetMaxNumSteps");
  if (opt.max_order > 0) Check(CVodeSetMaxOrd(mem.get(), opt.max_order), "CVodeSetMaxOrd");
  ApplyStepLimits(state.h);
}

void Cvode::Impl::Reinit(const State& state) {
  base = Stats();
  hist.Load(state);
  sundials::LoadState(state, n, N_VGetArrayPointer(y.get()));
  Check(CVodeReInit(mem.get(), state.time(), y.get()), "CVodeReInit");
  ApplyStepLimits(state.h);
}

IntegratorStats Cvode::Impl::Stats() const {
  long nst = 0, nni = 0, nje = 0, netf = 0;
  if (mem) {
    CVodeGetNumSteps(mem.get(), &nst);
    CVodeGetNumNonlinSolvIters(mem.get(), &nni);
    CVodeGetNumJacEvals(mem.get(), &nje);
    CVodeGetNumErrTestFails(mem.get(), &netf);
  }
  return sundials::AddStats(base, nst, nni, nje, netf, force_evals);
}

void Cvode::Impl::StepTo(State& state, int64_t k) {
  const double tout = state.TimeAt(k);
  long nst_before = 0;
  CVodeGetNumSteps(mem.get(), &nst_before);
  last.Invalidate();  // until this grid point is reached and written
  log.Clear();
  Check(CVodeSetStopTime(mem.get(), tout), "CVodeSetStopTime");
  sunrealtype tret = state.time();
  hist.Load(state);
  int flag = CV_SUCCESS;
  if (!sys->HasHistory()) {
    flag = CVode(mem.get(), tout, y.get(), &tret, CV_NORMAL);
    guard.RethrowIfFailed();
  } else {
    // one internal step per call: the history is committed after each accepted step
    for (long steps = 1;; ++steps) {
      if (steps > opt.max_num_steps) {
        flag = CV_TOO_MUCH_WORK;
        break;
      }
      flag = CVode(mem.get(), tout, y.get(), &tret, CV_ONE_STEP);
      guard.RethrowIfFailed();
      if (flag < 0) break;
      hist.Commit(*sys, tret, N_VGetArrayPointer(y.get()), n);
      if (flag == CV_TSTOP_RETURN || tret >= tout) break;
    }
  }
  if (flag < 0) {
    sunrealtype tcur = tret;
    CVodeGetCurrentTime(mem.get(), &tcur);
    sundials::ThrowSolveFailure(kCvodeNames, flag, log, opt.fixed_step, state.h, tcur, k, tout, state.n);
  }
  if (opt.fixed_step) {
    long nst_after = 0;
    sunrealtype hlast = 0.0;
    CVodeGetNumSteps(mem.get(), &nst_after);
    CVodeGetLastStep(mem.get(), &hlast);
    sundials::CheckStepHeld(kCvodeNames, state.h, tout, k, nst_after - nst_before, hlast);
  }
  // the acceleration from (2) at the grid point, then the state
  const auto yv = sundials::View(y.get());
  q = yv.head(n);
  v = yv.tail(n);
  EvalAcceleration(tout);
  sundials::StoreGridPoint(k, q, v, acc, state);
  hist.Store(state);
  last.Record(state);
}

Cvode::Cvode(CvodeOptions options) : options_(options) {}

Cvode::~Cvode() = default;

void Cvode::Initialize(const SecondOrderSystem& sys, State& state) {
  const CvodeOptions& o = options_;
  const int n = sys.size();
  sundials::CheckSetup(
      kCvodeNames.id,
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
  InitializeHistory(sys, state);
  m.hist.Load(state);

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
  sundials::AdvanceGrid(kCvodeNames.id, m, state, n_target, stats_);
}

}  // namespace rq
