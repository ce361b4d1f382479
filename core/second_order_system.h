// core/second_order_system.h: the one abstraction every integrator consumes.
//
//   M q'' + C q' + K q = f(t, q, q')                                   (1)
//
// sign convention (stated once, used everywhere): f is the applied force on the
// right-hand side, positive in the direction of positive q. gravity acting along +q
// is f = +m g; a spring pushing back when q exceeds a gap is f = -k (q - gap).
//
// the linear parts M, C, K are sparse, constant over a run and owned by the system.
// the nonlinear force f is a sum of ForceTerm objects (contact, stoppers, guards,
// ground-motion inertia, gravity), each with its Jacobian where it has one, and
// optionally switching functions s(t, q, q') whose sign change marks a kink or jump
// of f (a contact opening or closing) so that an integrator can locate it in time.
//
// modal specialisation (seed eq. 11-12): M = I, K = diag(omega^2), C possibly full.
// a system built with SecondOrderSystem::Modal() reports is_modal() and exposes
// omega_squared(); that is the form the exact integrator runs.
//
// history: a term may carry internal variables (the plastic deformation of a hysteretic
// spring) that depend on the path, not only on (t, q, q'). they live in State::history,
// not in the term: within a step every trial evaluation reads the history committed at
// the step start, and an integrator calls CommitHistory once per accepted step (or
// accepted sub-step) with the end-of-step state. the history-less calls evaluate from
// the virgin history (InitialHistory()).
//
// the system is immutable once built: state (q, q', time, history) lives in rq::State,
// so any solver can retry a step from the same state.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/types.h"

namespace rq {

// one additive contribution to f(t, q, q').
class ForceTerm {
 public:
  virtual ~ForceTerm() = default;
  virtual std::string Name() const = 0;

  // f (n) += contribution at (t, q (n), v (n)).
  virtual void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const = 0;

  // true when AddJacobian gives the exact partial derivatives.
  virtual bool HasJacobian() const { return false; }
  // dfdq, dfdv += d(contribution)/dq, d(contribution)/dv as triplets (n x n).
  virtual void AddJacobian(double /*t*/, const Vector& /*q*/, const Vector& /*v*/,
                           Triplets& /*dfdq*/, Triplets& /*dfdv*/) const {}

  // number of switching functions this term owns.
  virtual int NumSwitches() const { return 0; }
  // s[0 .. NumSwitches()) = switching functions at (t, q, v); f is smooth while no s
  // changes sign.
  virtual void Switches(double /*t*/, const Vector& /*q*/, const Vector& /*v*/,
                        double* /*s*/) const {}

  // number of history variables this term owns (0: f depends on (t, q, v) only).
  virtual int HistorySize() const { return 0; }
  // history[0 .. HistorySize()) = the virgin values at the start of a run.
  virtual void InitHistory(double* /*history*/) const {}
  // AddForce, AddJacobian and Switches with the history committed at the step start,
  // history[0 .. HistorySize()); the defaults forward to the history-less calls. a term
  // with history implements these and makes the history-less ones use its virgin history.
  virtual void AddForceWithHistory(double t, const Vector& q, const Vector& v,
                                   const double* /*history*/, Vector& f) const {
    AddForce(t, q, v, f);
  }
  virtual void AddJacobianWithHistory(double t, const Vector& q, const Vector& v,
                                      const double* /*history*/, Triplets& dfdq,
                                      Triplets& dfdv) const {
    AddJacobian(t, q, v, dfdq, dfdv);
  }
  virtual void SwitchesWithHistory(double t, const Vector& q, const Vector& v,
                                   const double* /*history*/, double* s) const {
    Switches(t, q, v, s);
  }
  // an accepted step ended at (t, q (n), v (n)): history[0 .. HistorySize()) holds the
  // values committed at its start and is updated in place to its end.
  virtual void CommitHistory(double /*t*/, const Vector& /*q*/, const Vector& /*v*/,
                             double* /*history*/) const {}

  // the one-dof form, for systems of one dof (q, v, f scalars) evaluated per step by the
  // exact integrator: AddForce1 returns f plus this term's contribution at (t, q, v) with
  // the committed history (nullptr when the term has none); Switches1 writes
  // s[0 .. NumSwitches()). an override does the same operations as AddForce(WithHistory)
  // and Switches(WithHistory) on one-entry vectors, so that both forms give the same bits.
  // the defaults go through those calls on one-entry vectors (they allocate).
  // HasScalarForm() is true when a term overrides both, so that the form allocates nothing.
  virtual bool HasScalarForm() const { return false; }
  // true when the contribution depends on none of t, q, v and the history (a constant
  // load): a one-dof system adds the terms of this kind that come first once, when they
  // are added (Force1 then starts from their sum, the same operations in the same order).
  virtual bool IsConstant() const { return false; }
  virtual double AddForce1(double t, double q, double v, const double* history, double f) const;
  virtual void Switches1(double t, double q, double v, const double* history, double* s) const;
};

class SecondOrderSystem {
 public:
  // general form: M, C, K are n x n.
  SecondOrderSystem(SparseMatrix mass, SparseMatrix damping, SparseMatrix stiffness);

  // modal form: omega_squared (n), modal damping c_tilde (n x n, may be non-diagonal).
  static SecondOrderSystem Modal(const Vector& omega_squared, const SparseMatrix& c_tilde);
  // modal form with diagonal damping 2 zeta_i omega_i: omega (n), zeta (n).
  static SecondOrderSystem ModalDiagonal(const Vector& omega, const Vector& zeta);

  int size() const { return n_; }
  const SparseMatrix& mass() const { return m_; }
  const SparseMatrix& damping() const { return c_; }
  const SparseMatrix& stiffness() const { return k_; }

  bool is_modal() const { return modal_; }
  // modal only: K = diag(omega_squared) (n).
  const Vector& omega_squared() const { return omega2_; }

  void AddForceTerm(std::shared_ptr<const ForceTerm> term);
  const std::vector<std::shared_ptr<const ForceTerm>>& force_terms() const { return terms_; }

  // f (n) = sum of the force terms at (t, q, v), from the virgin history.
  void Force(double t, const Vector& q, const Vector& v, Vector& f) const;
  // f (n) = sum of the force terms at (t, q, v) with the committed history
  // (HistorySize(); may be empty when HistorySize() is 0).
  void Force(double t, const Vector& q, const Vector& v, const Vector& history,
             Vector& f) const;
  // f (n) += sum of the force terms (no zeroing first), with the committed history.
  void AddForces(double t, const Vector& q, const Vector& v, const Vector& history,
                 Vector& f) const;
  // true when every term has an exact Jacobian (also true with no terms).
  bool HasForceJacobian() const;
  // dfdq, dfdv (n x n) of the total nonlinear force; terms without a Jacobian add nothing.
  void ForceJacobian(double t, const Vector& q, const Vector& v, SparseMatrix& dfdq,
                     SparseMatrix& dfdv) const;
  void ForceJacobian(double t, const Vector& q, const Vector& v, const Vector& history,
                     SparseMatrix& dfdq, SparseMatrix& dfdv) const;
  // appends every term's Jacobian triplets (n x n) to dfdq, dfdv (not cleared first).
  void AddJacobianTriplets(double t, const Vector& q, const Vector& v, const Vector& history,
                           Triplets& dfdq, Triplets& dfdv) const;

  // the one-dof form (ForceTerm::AddForce1): for a system of one dof, f at (t, q, v) with
  // the committed history (HistorySize() values; nullptr when 0): the bits of Force on
  // one-entry vectors. no size checks: the caller holds a one-dof system.
  // (the first term is called before the loop: with one term, such as a contact after
  // gravity, its arguments then come straight from the caller, not from the loop's spills)
  double Force1(double t, double q, double v, const double* history) const {
    double f = leading_constant_;  // 0 + the leading constant terms (IsConstant)
    auto e = entries_.begin() + n_leading_constant_;
    const auto end = entries_.end();
    if (e == end) return f;
    f = e->term->AddForce1(t, q, v, e->history_size > 0 ? history + e->history_offset : nullptr,
                           f);
    for (++e; e != end; ++e)
      f = e->term->AddForce1(t, q, v, e->history_size > 0 ? history + e->history_offset : nullptr,
                             f);
    return f;
  }
  // s (NumSwitches()) at (t, q, v) for a system of one dof (the bits of Switches; the
  // first term before the loop, as in Force1).
  void Switches1(double t, double q, double v, const double* history, double* s) const {
    auto sw = switching_.begin();
    const auto end = switching_.end();
    if (sw == end) return;
    sw->term->Switches1(t, q, v, sw->history_size > 0 ? history + sw->history_offset : nullptr,
                        s + sw->offset);
    for (++sw; sw != end; ++sw)
      sw->term->Switches1(t, q, v, sw->history_size > 0 ? history + sw->history_offset : nullptr,
                          s + sw->offset);
  }
  // one dof, and every term has the one-dof form (Force1 and Switches1 allocate nothing).
  bool HasScalarForm() const;

  int NumSwitches() const { return n_switches_; }
  // s (NumSwitches()) = all switching functions at (t, q, v).
  void Switches(double t, const Vector& q, const Vector& v, Vector& s) const;
  void Switches(double t, const Vector& q, const Vector& v, const Vector& history,
                Vector& s) const;

  // total number of history variables of the terms.
  int HistorySize() const { return n_history_; }
  bool HasHistory() const { return n_history_ > 0; }
  // (HistorySize()) every term's virgin history, at its offset.
  const Vector& InitialHistory() const { return initial_history_; }
  // an accepted step ended at (t, q (n), v (n)): history (HistorySize()), committed at
  // its start, becomes the history at its end.
  void CommitHistory(double t, const Vector& q, const Vector& v, Vector& history) const;

  // acceleration a (n) consistent with (t, q, v): M a = f - C v - K q.
  Vector Acceleration(double t, const Vector& q, const Vector& v) const;
  Vector Acceleration(double t, const Vector& q, const Vector& v, const Vector& history) const;

 private:
  SecondOrderSystem() = default;
  void Check() const;

  int n_ = 0;
  SparseMatrix m_, c_, k_;
  bool modal_ = false;
  Vector omega2_;
  std::vector<std::shared_ptr<const ForceTerm>> terms_;
  struct Switching {
    const ForceTerm* term;  // owned by terms_
    int offset;             // its first switching function in the system's list
    int history_offset;     // as in Entry
    int history_size;
  };
  std::vector<Switching> switching_;
  int n_switches_ = 0;
  struct Entry {
    const ForceTerm* term;  // owned by terms_
    int history_offset;     // its first history variable in the system's list
    int history_size;       // 0: called through the history-less interface
  };
  std::vector<Entry> entries_;  // every term, in the order of terms_
  int n_history_ = 0;
  Vector initial_history_;  // (n_history_)
  // one dof: the first n_leading_constant_ terms are constant (ForceTerm::IsConstant), and
  // leading_constant_ is Force1's sum of them, from 0
  int n_leading_constant_ = 0;
  double leading_constant_ = 0.0;
  // history pointer of entry e (nullptr when it has none).
  const double* HistoryOf(const Entry& e, const Vector& history) const {
    return e.history_size > 0 ? history.data() + e.history_offset : nullptr;
  }
  void CheckHistory(const Vector& history) const;
};

// the state an integrator advances. time is t0 + n h: never accumulated.
struct State {
  double t0 = 0.0;   // s
  double h = 0.0;    // s, the grid step (fixed-step size, or output spacing for adaptive)
  int64_t n = 0;     // grid steps taken
  Vector q, v, a;    // (n_dof) displacement, velocity, acceleration at time()
  // low-order parts of q and v for compensated (Kahan) summation; integrators that
  // do not use them leave them empty. the true state is q + q_lo, v + v_lo.
  Vector q_lo, v_lo;
  // (SecondOrderSystem::HistorySize()) the history committed at time(); an integrator's
  // Initialize sets it to the virgin history when it is empty.
  Vector history;

  double time() const { return t0 + static_cast<double>(n) * h; }
  double TimeAt(int64_t step) const { return t0 + static_cast<double>(step) * h; }
};

// a state at rest at t0 with grid step h (history empty: the integrator fills it).
State MakeState(int n_dof, double t0, double h);

// for an integrator's Initialize: state.history = sys.InitialHistory() when empty;
// otherwise its size must be sys.HistorySize() (InputError naming both sizes).
void InitializeHistory(const SecondOrderSystem& sys, State& state);

}  // namespace rq
