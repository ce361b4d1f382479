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
// the system is immutable once built: state (q, q', time) lives in rq::State, so any
// solver can retry a step from the same state.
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

  // f (n) = sum of the force terms at (t, q, v).
  void Force(double t, const Vector& q, const Vector& v, Vector& f) const;
  // true when every term has an exact Jacobian (also true with no terms).
  bool HasForceJacobian() const;
  // dfdq, dfdv (n x n) of the total nonlinear force; terms without a Jacobian add nothing.
  void ForceJacobian(double t, const Vector& q, const Vector& v, SparseMatrix& dfdq,
                     SparseMatrix& dfdv) const;

  int NumSwitches() const { return n_switches_; }
  // s (NumSwitches()) = all switching functions at (t, q, v).
  void Switches(double t, const Vector& q, const Vector& v, Vector& s) const;

  // acceleration a (n) consistent with (t, q, v): M a = f - C v - K q.
  Vector Acceleration(double t, const Vector& q, const Vector& v) const;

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
  };
  std::vector<Switching> switching_;
  int n_switches_ = 0;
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

  double time() const { return t0 + static_cast<double>(n) * h; }
  double TimeAt(int64_t step) const { return t0 + static_cast<double>(step) * h; }
};

// a state at rest at t0 with grid step h.
State MakeState(int n_dof, double t0, double h);

}  // namespace rq
