// solvers/exact_modal.h: the exact time integration of seed §5.2.
//
// for a modal system (M = I, K = diag omega^2, seed eq. 11-12) every modal equation
//
//   z_i'' + c_ii z_i' + omega_i^2 z_i = p_i(t),   p_i = f_i(t, q, q') - sum_{j!=i} C_ij q_j'
//
// is integrated in closed form over each step, with p approximated by a polynomial of
// degree m that interpolates p at m + 1 nodes theta_j h of the step (solvers/
// modal_transfer.h gives the closed form, accurate for every omega h):
//   m = 0: one node, theta = 0 (p held at its start value: explicit, order 1);
//   m = 1: theta = 0, 1 (p linear between the step ends, the paper's choice; order 2);
//   m = 2: theta = 0, 1/2, 1 (Lobatto; order 4);
//   m = 3: theta = 0, (5 - sqrt 5)/10, (5 + sqrt 5)/10, 1 (Lobatto; order 6).
// the interpolant is exact for forcing that is a polynomial in t of degree <= m.
// p at the nodes depends on the unknown states there, so each step iterates (fixed
// point): nodal states from the current nodal forces, forces from those states, until
// the largest change of a nodal force (the unbalanced force, in N) is below
// force_atol + force_rtol max|p|. the first guess extrapolates the previous step's
// polynomial. p at theta = 1 is reused as the next step's p at theta = 0.
//
// the state update adds the step's increment with compensated (Kahan) summation, so
// that 1e8 tiny increments do not lose their low-order bits (State::q_lo, v_lo).
//
// impacts: the iteration's fixed point converges when the force changes little over a
// step (the contraction factor is about the contact stiffness times h^2 / 6 per unit
// modal mass). when a (sub)step has not converged after `subdivide_after` iterations (or
// max_iterations at the finest level), it is retried as two halves from the same start
// state, down to h / 2^max_subdivisions: local step subdivision at an impact onset, the
// seed's "very small time increments" where they are needed. the pieces that follow in
// the same grid step keep the smaller length; the next grid step tries the full step
// again. at the finest level (or with max_subdivisions 0), after `aitken_after` plain
// iterations the update is relaxed by Aitken's delta^2 factor (Irons & Tuck 1969; Kuttler & Wall 2008, eq. 44): P <- P + w_k r_k with
//   w_k = -w_{k-1} (r_{k-1} . (r_k - r_{k-1})) / |r_k - r_{k-1}|^2,
// r_k = G(P_k) - P_k the change the plain iteration would make, which damps the
// oscillation of a stiff contact between two iterates (a last resort: halving first keeps
// the pieces short enough to resolve the contact). IntegratorStats::rejected counts
// the halvings.
//
// events: where the system has switching functions (a contact opening or closing), a
// sign change over a step is located by Illinois regula falsi on the sub-step length,
// the step is split there and continued, so the kink of f falls on a step boundary.
//
// history (second_order_system.h): every force in a (sub)step reads the history
// committed at its start; each accepted piece, a grid step or a sub-step ending at a
// located event, commits the history at its end, and p at that point is re-evaluated
// with the new history. a hysteretic spring's yield onset and reversals are switches,
// so the plastic path is resolved at the located events, not at the grid.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "solvers/grid_point_stamp.h"
#include "solvers/integrator.h"
#include "solvers/modal_transfer.h"

namespace rq {

struct ExactModalOptions {
  int degree = 1;              // m, 0..3
  double force_rtol = 1e-12;   // unbalanced force tolerance, relative to max |p|
  double force_atol = 1e-12;   // N
  int max_iterations = 50;
  bool locate_events = true;
  bool compensated = true;     // Kahan summation of the state increments
  int max_events_per_step = 32;
  int max_subdivisions = 10;   // halvings of a step whose iteration fails (0: none)
  int subdivide_after = 25;    // iterations before a step that can still be halved is so
  int aitken_after = 6;        // plain iterations before Aitken relaxation (0: never)
  // the largest h (|c| + omega) of a mode a step may cross; a longer step is refused at
  // Initialize, naming the mode. the default is just below what ComputeModalTransfer itself
  // refuses (beyond 2^198 = 4e59: 200 halvings); studies lower it to Limits().max_modal_rho
  double max_step_rho = 1e59;
  std::string dt_key = "integrator.dt_s";  // how a refusal of the step names it (a JSON path)

  void Validate() const;       // throws InputError
};

class ExactModal final : public Integrator {
 public:
  explicit ExactModal(ExactModalOptions options = {});
  std::string Name() const override { return "exact"; }
  void Initialize(const SecondOrderSystem& sys, State& state) override;
  // a state changed outside since the last call (n, t0, h, q or v) is noticed: the
  // integrator is initialised again from it (the counters keep counting). a step that
  // fails (StepFailure, or any exception from a force term) leaves the state at its grid
  // start.
  void AdvanceTo(State& state, int64_t n_target) override;
  // one grid step.
  void Step(State& state);
  // halvings the last grid step ended with (0: it was taken whole).
  int last_subdivision_level() const { return level_; }

  const ExactModalOptions& options() const { return opt_; }
  // the node positions theta_j (m + 1) of a degree.
  static std::vector<double> Nodes(int degree);

 private:
  static constexpr int kMaxNodes = ModalTransfer::kMaxDegree + 1;
  // closed-form weights that give the state at node theta_j of a step of length L
  // from the start state and the nodal forces P_0..P_m (per mode).
  struct NodeWeights {
    double ezz, ezv, evz, evv;
    double wz[kMaxNodes], wv[kMaxNodes];
  };
  struct Plan {
    double length = 0;
    // weights[j * n + i]: node j = 1..m (index j-1), mode i
    std::vector<NodeWeights> weights;
  };
  void BuildPlan(double length, Plan& plan) const;
  // iterates one (sub)step of `plan` from `state` at time t_begin: P(0) is p at the
  // start, P(1..m) are guessed (extrapolated when `predict`) and on return hold the
  // converged nodal forces; EndState() then gives the end state. returns iterations;
  // throws StepFailure when it does not converge.
  // `budget` iterations at most (a StepFailure after them).
  int SolveStep(const Plan& plan, double t_begin, const State& state, bool predict,
                int budget);
  template <int N>
  static void Increment(const NodeWeights& w, double q0, double v0, const double* const* p,
                        int i, double& dz, double& dv);
  template <int N>
  int SolveStepN(const Plan& plan, double t_begin, const State& state, bool predict,
                 int budget);
  // the parts of the fixed point SolveStepN and TryWholeStepN share. GuessN: the first
  // guess of P(1..N-1), the previous step's polynomial extrapolated or P(0).
  template <int N>
  void GuessN(bool extrapolate);
  // the nodal states (zn_, vn_) from the nodal forces p (N pointers), the forces there
  // into p_new_; `evals` counts the evaluations.
  template <int N>
  void NodalPassN(const Plan& plan, double t_begin, const double* q0, const double* v0,
                  const double* const* p, int64_t& evals);
  // how the plain iterations ended: at `it`, converged (r <= tolerance), or at a force
  // not finite (r infinite), at `last` or at a non-finite r.
  struct FixedPoint {
    int it = 0;
    double r = 0, scale = 0;
    bool converged = false, not_finite = false;
  };
  // the plain fixed point (P <- G(P)) of P(1..N-1), iterations first..last.
  template <int N>
  FixedPoint PlainIterationsN(const Plan& plan, double t_begin, const double* q0,
                              const double* v0, int first, int last, int64_t& evals);
  // the iterations SolvePiece gives a step at level 0
  int WholeStepBudget() const {
    return opt_.max_subdivisions > 0 ? std::min(opt_.subdivide_after, opt_.max_iterations)
                                     : opt_.max_iterations;
  }
  // Step up to grid step n_target.
  void Steps(State& state, int64_t n_target);
  // SolveStep over `length` from t_begin, halving the piece when it fails (`length` may
  // shrink: on return it is the piece solved, with its plan in *plan).
  void SolvePiece(double t_begin, const State& state, bool full, double& length,
                  const Plan*& plan);
  void StepPieces(State& state);
  // the common grid step, taken whole: it converges within the budget and no switch
  // changes sign over it. the same arithmetic as StepPieces' first piece, without its
  // bookkeeping; returns false, having changed nothing but scratch (state, P(0), stats
  // untouched), when the step needs StepPieces (an event, a halving), which then takes
  // it from its start.
  bool TryWholeStep(State& state);
  template <int N>
  bool TryWholeStepN(State& state);
  // one mode: TryWholeStep repeated up to grid step n_target or the first step that needs
  // StepPieces, with the state in locals (the same operations, the same bits).
  void WholeSteps1(State& state, int64_t n_target);
  template <int N, bool kScalar>  // kScalar: scalar_
  void WholeSteps1N(State& state, int64_t n_target);
  void SaveGridStart(const State& state);
  void RestoreGridStart(State& state);
  template <int N>
  void EndStateN(const Plan& plan, const State& state, Vector& q, Vector& v);
  // p at node `node` (zn_, vn_) into out (n); EvalNodeForce counts it in the stats.
  void EvalNodeForce(double t, int node, double* out) {
    NodeForce(t, node, out);
    ++stats_.force_evals;
  }
  void NodeForce(double t, int node, double* out);
  void SetAcceleration(State& state) const;
  double* P(int node) { return bank_[cur_].data() + static_cast<size_t>(node) * n_; }
  // n doubles; a plain loop, so that one dof costs no memmove call
  void CopyForces(const double* from, double* to) const {
    for (int i = 0; i < n_; ++i) to[i] = from[i];
  }
  double* Pprev(int node) { return bank_[cur_ ^ 1].data() + static_cast<size_t>(node) * n_; }
  // makes the end state of the last EndState() the state; t_end is its time.
  void Commit(State& state, double t_end);
  // end state of a solved (sub)step into q, v (and the compensated increments).
  void EndState(const Plan& plan, const State& state, Vector& q, Vector& v);

  ExactModalOptions opt_;
  const SecondOrderSystem* sys_ = nullptr;
  int n_ = 0, m_ = 0, nodes_ = 1;
  std::vector<double> theta_;
  Vector c_diag_, k_diag_;
  SparseMatrix c_off_;
  bool has_off_ = false;
  // inverse Vandermonde (a_k from nodal values) and the extrapolation of the
  // previous step's polynomial to this step's nodes.
  double vinv_[kMaxNodes][kMaxNodes] = {};
  double extrap_[kMaxNodes][kMaxNodes] = {};

  // main_plan_: a whole grid step; piece_plan_: a shorter piece of one (after an event
  // or a halving); sub_plan_: the trial lengths of event location
  Plan main_plan_, piece_plan_, sub_plan_;
  // nodal forces of this step and the previous one: bank_[cur_] holds node j at
  // [j n, (j+1) n); p_new_ the iterate's new values. zn_, vn_: nodal states (n).
  std::vector<double> bank_[2], p_new_;
  int cur_ = 0;
  bool events_ = false;
  // one dof whose terms all have the one-dof form (SecondOrderSystem::HasScalarForm)
  bool scalar_ = false;
  // TryWholeStep applies: at level 0 the iteration is never relaxed (max_subdivisions > 0
  // or no Aitken), so the plain fixed point of SolveStepN is the whole story
  bool whole_fast_ = false;
  std::array<Vector, kMaxNodes> zn_, vn_;
  Vector f_buf_, s_start_, s_end_, s_full_end_, q_trial_, v_trial_, yq_, yv_;
  // Aitken: the previous residual (m n) and factor
  std::vector<double> r_prev_;
  // the grid step's start, saved before its first partial commit (restored on failure)
  Vector save_q_, save_v_, save_qlo_, save_vlo_, save_hist_;
  bool saved_ = false;
  int level_ = 0;              // halvings in force for the rest of the grid step
  std::vector<int> sign_;
  bool has_prev_ = false;
  // the grid point AdvanceTo returned last: a state that differs from it was changed
  // outside, and Initialize starts afresh from it
  GridPointStamp last_;
  // p at the start of the next (sub)step (P(0)) is evaluated when that step starts, not
  // when the previous one commits: a force that fails there then fails the step it
  // belongs to, with the state still at that step's start
  bool p0_pending_ = false;
  double p0_time_ = 0.0;
  // throws StepFailure (grid step `step`) when p there is not finite
  void EnsureStartForce(int64_t step);
  [[noreturn]] static void ThrowStartForce(int i, double p, double t, int64_t step);
  // the history committed at the start of the (sub)step under way: the state's
  const Vector* history_ = nullptr;
  bool has_history_ = false;
};

}  // namespace rq
