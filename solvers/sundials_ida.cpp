#include "solvers/sundials_ida.h"

#include <ida/ida.h>
#include <ida/ida_ls.h>

#include <vector>

#include "solvers/sundials_common.h"

namespace rq {

namespace {

// IDA's default Newton convergence coefficient (epcon).
constexpr double kNewtonCoefficient = 0.33;

// how the messages name this adapter
const sundials::SolverNames kNames{"ida", "IDA", &IDAGetReturnFlagName};

struct IdaMemDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};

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

  // iteration matrix (3): assembled from Eigen matrices when the pattern of the terms'
  // triplets changes (and for our own differences), otherwise refilled in place (Refill)
  SparseMatrix dfdq, dfdv, jac;
  Triplets jac_triplets;
  sundials::GrowingPattern pattern;
  // the refill, for the pattern of the triplets ptq, ptv (the rows and columns only): the
  // triplets' slots in dfdq, dfdv (and whether each is its slot's first), the slot in jac
  // of each entry of Assemble's list, and each jac slot's place in the SUNMatrix data
  sundials::RefillMaps refill;
  Triplets tq, tv, ptq, ptv;

  // callback workspace (n), preallocated
  Vector q, v, f, rhs, acc;
  int64_t force_evals = 0;

  sundials::HistoryCommit hist;  // the history committed at the solver's current step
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
  // (3) from dfdq, dfdv into j: the triplets of every block, jac, then the copy.
  void Assemble(double cj, SUNMatrix j);
  // after Assemble from the terms' triplets tq, tv: the maps of Refill for their pattern.
  void BuildRefill();
  // (3) into j for triplets tq, tv of the pattern of the last BuildRefill, with the same
  // sums in the same order as Assemble (setFromTriplets sums duplicates in list order,
  // the copies add each value to 0.0): the same bits, and nothing allocated.
  void Refill(double cj, SUNMatrix j);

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
  sundials::FixedStepWeights(y, w, self->opt.rtol, self->opt.atol);
  return 0;
}

void Ida::Impl::EvalResidual(double t, const double* yd, const double* ypd, double* r) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  sys->Force(t, q, v, hist.history(), f);
  ++force_evals;
  sundials::ThrowIfNotFinite(kNames.id, t, f);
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
  sundials::EvalAcceleration(kNames.id, *sys, mass, t, q, v, hist.history(), f, rhs, acc,
                             force_evals);
}

void Ida::Impl::EvalJacobian(double t, double cj, const double* yd, SUNMatrix j) {
  q = Eigen::Map<const Vector>(yd, n);
  v = Eigen::Map<const Vector>(yd + n, n);
  if (own_differences) {
    differences.Evaluate(*sys, t, q, v, hist.history(), opt.rtol, opt.atol, dfdq, dfdv,
                         force_evals);
    Assemble(cj, j);
    return;
  }
  // SecondOrderSystem::ForceJacobian's triplets, into lists that keep their capacity
  tq.clear();
  tv.clear();
  sys->AddJacobianTriplets(t, q, v, hist.history(), tq, tv);
  if (refill.ok && sundials::SamePattern(tq, ptq) && sundials::SamePattern(tv, ptv)) {
    Refill(cj, j);
    return;
  }
  dfdq.resize(n, n);
  dfdv.resize(n, n);
  dfdq.setFromTriplets(tq.begin(), tq.end());
  dfdv.setFromTriplets(tv.begin(), tv.end());
  Assemble(cj, j);
  BuildRefill();
  ptq = tq;
  ptv = tv;
}

void Ida::Impl::Assemble(double cj, SUNMatrix j) {
  // (3): [c_j I, -I; K - df/dq, C - df/dv + c_j M], the full diagonal structural
  jac_triplets.clear();
  for (int i = 0; i < n; ++i) {
    jac_triplets.emplace_back(i, i, cj);
    jac_triplets.emplace_back(i, n + i, -1.0);
    jac_triplets.emplace_back(n + i, n + i, 0.0);
  }
  sundials::AddBlock(sys->stiffness(), n, 0, 1.0, jac_triplets);
  sundials::AddBlock(dfdq, n, 0, -1.0, jac_triplets);
  sundials::AddBlock(sys->damping(), n, n, 1.0, jac_triplets);
  sundials::AddBlock(dfdv, n, n, -1.0, jac_triplets);
  sundials::AddBlock(sys->mass(), n, n, cj, jac_triplets);
  jac.resize(2 * n, 2 * n);
  jac.setFromTriplets(jac_triplets.begin(), jac_triplets.end());
  sundials::WriteJacobian(kNames, opt.sparse, jac, j, pattern, ls.get());
}

void Ida::Impl::BuildRefill() {
  refill.Build(tq, dfdq, tv, dfdv, jac_triplets, jac, opt.sparse, pattern);
}

void Ida::Impl::Refill(double cj, SUNMatrix j) {
  // Assemble's list of triplets, in its order
  sundials::SlotWriter w = refill.Begin(tq, tv);
  const Vector &dq = refill.dq, &dv = refill.dv;
  const auto put = [&w](double x) { w.Put(x); };
  const auto block = [&w](const SparseMatrix& b, double scale) { w.Block(b, scale); };
  const auto values = [&](const Vector& b, double scale) {
    for (Eigen::Index i = 0; i < b.size(); ++i) put(scale * b[i]);
  };
  for (int i = 0; i < n; ++i) {
    put(cj);
    put(-1.0);
    put(0.0);
  }
  block(sys->stiffness(), 1.0);
  values(dq, -1.0);
  block(sys->damping(), 1.0);
  values(dv, -1.0);
  block(sys->mass(), cj);
  sundials::WriteValues(opt.sparse, pattern, refill.target, refill.jv, j);
}

void Ida::Impl::Check(int flag, const char* call) const {
  sundials::CheckCall(kNames, flag, call, log);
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
    Check(IDASetMinStep(mem.get(), h * (1.0 - sundials::kMinStepSlack)), "IDASetMinStep");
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
    Check(IDASetNonlinConvCoef(mem.get(), kNewtonCoefficient * sundials::kFixedStepWeightScale),
          "IDASetNonlinConvCoef");
  } else {
    Check(IDASStolerances(mem.get(), opt.rtol, opt.atol), "IDASStolerances");
  }
  nls = sundials::MakeNewton(yy.get(), ctx.get());
  Check(IDASetNonlinearSolver(mem.get(), nls.get()), "IDASetNonlinearSolver");
  sundials::MakeLinearSolver(opt.sparse, *sys, nn, yy.get(), ctx.get(), a, ls);
  Check(IDASetLinearSolver(mem.get(), ls.get(), a.get()), "IDASetLinearSolver");
  if (analytic_jacobian || own_differences)
    Check(IDASetJacFn(mem.get(), &Impl::Jac), "IDASetJacFn");
  Check(IDASetMaxNumSteps(mem.get(), opt.max_num_steps), "IDASetMaxNumSteps");
  if (opt.max_order > 0) Check(IDASetMaxOrd(mem.get(), opt.max_order), "IDASetMaxOrd");
  ApplyStepLimits(state.h);
}

void Ida::Impl::Reinit(const State& state) {
  base = Stats();
  hist.Load(state);
  LoadState(state);
  Check(IDAReInit(mem.get(), state.time(), yy.get(), yp.get()), "IDAReInit");
  ApplyStepLimits(state.h);
}

IntegratorStats Ida::Impl::Stats() const {
  long nst = 0, nni = 0, nje = 0, netf = 0;
  if (mem) {
    IDAGetNumSteps(mem.get(), &nst);
    IDAGetNumNonlinSolvIters(mem.get(), &nni);
    IDAGetNumJacEvals(mem.get(), &nje);
    IDAGetNumErrTestFails(mem.get(), &netf);
  }
  return sundials::AddStats(base, nst, nni, nje, netf, force_evals);
}

void Ida::Impl::StepTo(State& state, int64_t k) {
  const double tout = state.TimeAt(k);
  long nst_before = 0;
  IDAGetNumSteps(mem.get(), &nst_before);
  last.Invalidate();  // until this grid point is reached and written
  log.Clear();
  Check(IDASetStopTime(mem.get(), tout), "IDASetStopTime");
  sunrealtype tret = state.time();
  hist.Load(state);
  int flag = IDA_SUCCESS;
  if (!sys->HasHistory()) {
    flag = IDASolve(mem.get(), tout, &tret, yy.get(), yp.get(), IDA_NORMAL);
    guard.RethrowIfFailed();
  } else {
    // one internal step per call: the history is committed after each accepted step
    for (long steps = 1;; ++steps) {
      if (steps > opt.max_num_steps) {
        flag = IDA_TOO_MUCH_WORK;
        break;
      }
      flag = IDASolve(mem.get(), tout, &tret, yy.get(), yp.get(), IDA_ONE_STEP);
      guard.RethrowIfFailed();
      if (flag < 0) break;
      hist.Commit(*sys, tret, N_VGetArrayPointer(yy.get()), n);
      if (flag == IDA_TSTOP_RETURN || tret >= tout) break;
    }
  }
  if (flag < 0) {
    sunrealtype tcur = tret;
    IDAGetCurrentTime(mem.get(), &tcur);
    sundials::ThrowSolveFailure(kNames, flag, log, opt.fixed_step, state.h, tcur, k, tout, state.n);
  }
  if (opt.fixed_step) {
    long nst_after = 0;
    sunrealtype hlast = 0.0;
    IDAGetNumSteps(mem.get(), &nst_after);
    IDAGetLastStep(mem.get(), &hlast);
    sundials::CheckStepHeld(kNames, state.h, tout, k, nst_after - nst_before, hlast);
  }
  // the acceleration from (1) at the grid point, then the state
  const auto yv = sundials::View(yy.get());
  q = yv.head(n);
  v = yv.tail(n);
  EvalAcceleration(tout);
  sundials::StoreGridPoint(k, q, v, acc, state);
  hist.Store(state);
  last.Record(state);
}

Ida::Ida(IdaOptions options) : options_(options) {}

Ida::~Ida() = default;

void Ida::Initialize(const SecondOrderSystem& sys, State& state) {
  const IdaOptions& o = options_;
  const int n = sys.size();
  sundials::CheckSetup(kNames.id,
                       {o.rtol, o.atol, o.max_step_s, o.max_num_steps, o.max_order, 5, o.sparse},
                       sys, state);

  impl_ = std::make_unique<Impl>(o);
  Impl& m = *impl_;
  m.sys = &sys;
  m.n = n;
  m.analytic_jacobian = sys.HasForceJacobian();
  m.own_differences = o.fixed_step && !m.analytic_jacobian;
  if (m.own_differences) m.differences.Resize(n);
  m.mass.Factor(sys);
  for (Vector* w : {&m.q, &m.v, &m.f, &m.rhs, &m.acc}) w->setZero(n);
  InitializeHistory(sys, state);
  m.hist.Load(state);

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
  sundials::AdvanceGrid(kNames.id, m, state, n_target, stats_);
}

}  // namespace rq
