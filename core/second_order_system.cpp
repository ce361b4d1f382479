#include "core/second_order_system.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <sstream>
#include <stdexcept>

#include "core/verify.h"

namespace rq {

SecondOrderSystem::SecondOrderSystem(SparseMatrix mass, SparseMatrix damping,
                                     SparseMatrix stiffness)
    : n_(static_cast<int>(mass.rows())),
      m_(std::move(mass)),
      c_(std::move(damping)),
      k_(std::move(stiffness)) {
  m_.makeCompressed();
  c_.makeCompressed();
  k_.makeCompressed();
  Check();
}

SecondOrderSystem SecondOrderSystem::Modal(const Vector& omega_squared,
                                           const SparseMatrix& c_tilde) {
  const int n = static_cast<int>(omega_squared.size());
  RQ_VERIFY(c_tilde.rows() == n && c_tilde.cols() == n,
            "modal damping must be " << n << " x " << n << ", got " << c_tilde.rows()
                                     << " x " << c_tilde.cols());
  for (int i = 0; i < n; ++i)
    RQ_VERIFY(omega_squared[i] >= 0.0,
              "omega^2 of mode " << i << " must be >= 0, got " << omega_squared[i]);
  SecondOrderSystem s;
  s.n_ = n;
  s.m_.resize(n, n);
  s.m_.setIdentity();
  s.k_.resize(n, n);
  Triplets kt;
  for (int i = 0; i < n; ++i) kt.emplace_back(i, i, omega_squared[i]);
  s.k_.setFromTriplets(kt.begin(), kt.end());
  s.c_ = c_tilde;
  s.c_.makeCompressed();
  s.modal_ = true;
  s.omega2_ = omega_squared;
  s.Check();
  return s;
}

SecondOrderSystem SecondOrderSystem::ModalDiagonal(const Vector& omega, const Vector& zeta) {
  const int n = static_cast<int>(omega.size());
  RQ_VERIFY(zeta.size() == n, "zeta must have " << n << " entries, got " << zeta.size());
  SparseMatrix c(n, n);
  Triplets ct;
  for (int i = 0; i < n; ++i) ct.emplace_back(i, i, 2.0 * zeta[i] * omega[i]);
  c.setFromTriplets(ct.begin(), ct.end());
  return Modal(omega.cwiseAbs2(), c);
}

void SecondOrderSystem::Check() const {
  RQ_VERIFY(n_ > 0, "a system needs at least one degree of freedom");
  RQ_VERIFY(m_.rows() == n_ && m_.cols() == n_, "M must be " << n_ << " x " << n_);
  RQ_VERIFY(c_.rows() == n_ && c_.cols() == n_,
            "C must be " << n_ << " x " << n_ << ", got " << c_.rows() << " x " << c_.cols());
  RQ_VERIFY(k_.rows() == n_ && k_.cols() == n_,
            "K must be " << n_ << " x " << n_ << ", got " << k_.rows() << " x " << k_.cols());
}

void SecondOrderSystem::AddForceTerm(std::shared_ptr<const ForceTerm> term) {
  RQ_VERIFY(term != nullptr, "null force term");
  const int nh = term->HistorySize();
  RQ_VERIFY(nh >= 0, "force term '" << term->Name() << "' has " << nh << " history variables");
  if (term->NumSwitches() > 0) {
    switching_.push_back({term.get(), n_switches_, n_history_, nh});
    n_switches_ += term->NumSwitches();
  }
  if (n_ == 1 && nh == 0 && term->IsConstant() &&
      n_leading_constant_ == static_cast<int>(entries_.size())) {
    leading_constant_ = term->AddForce1(0.0, 0.0, 0.0, nullptr, leading_constant_);
    ++n_leading_constant_;
  }
  entries_.push_back({term.get(), n_history_, nh});
  if (nh > 0) {
    initial_history_.conservativeResize(n_history_ + nh);
    term->InitHistory(initial_history_.data() + n_history_);
    n_history_ += nh;
  }
  terms_.push_back(std::move(term));
}

void SecondOrderSystem::CheckHistory(const Vector& history) const {
  RQ_VERIFY(n_history_ == 0 || history.size() == n_history_,
            "history has " << history.size() << " entries, the system " << n_history_);
}

void SecondOrderSystem::Force(double t, const Vector& q, const Vector& v, Vector& f) const {
  Force(t, q, v, initial_history_, f);
}

void SecondOrderSystem::Force(double t, const Vector& q, const Vector& v, const Vector& history,
                              Vector& f) const {
  if (f.size() != n_) f.resize(n_);
  double* fp = f.data();
  // (one dof: a store; gcc turns the loop into a memset call, 12 instructions more)
  if (n_ == 1)
    fp[0] = 0.0;
  else
    for (int i = 0; i < n_; ++i) fp[i] = 0.0;
  AddForces(t, q, v, history, f);
}

void SecondOrderSystem::AddForces(double t, const Vector& q, const Vector& v,
                                  const Vector& history, Vector& f) const {
  if (n_history_ > 0) CheckHistory(history);
  for (const Entry& e : entries_) {
    if (e.history_size > 0)
      e.term->AddForceWithHistory(t, q, v, HistoryOf(e, history), f);
    else
      e.term->AddForce(t, q, v, f);
  }
}

void SecondOrderSystem::CommitHistory(double t, const Vector& q, const Vector& v,
                                      Vector& history) const {
  if (n_history_ == 0) return;
  CheckHistory(history);
  for (const Entry& e : entries_)
    if (e.history_size > 0) e.term->CommitHistory(t, q, v, history.data() + e.history_offset);
}

bool SecondOrderSystem::HasForceJacobian() const {
  for (const auto& term : terms_)
    if (!term->HasJacobian()) return false;
  return true;
}

void SecondOrderSystem::ForceJacobian(double t, const Vector& q, const Vector& v,
                                      SparseMatrix& dfdq, SparseMatrix& dfdv) const {
  ForceJacobian(t, q, v, initial_history_, dfdq, dfdv);
}

void SecondOrderSystem::ForceJacobian(double t, const Vector& q, const Vector& v,
                                      const Vector& history, SparseMatrix& dfdq,
                                      SparseMatrix& dfdv) const {
  Triplets tq, tv;
  AddJacobianTriplets(t, q, v, history, tq, tv);
  dfdq.resize(n_, n_);
  dfdv.resize(n_, n_);
  dfdq.setFromTriplets(tq.begin(), tq.end());
  dfdv.setFromTriplets(tv.begin(), tv.end());
}

void SecondOrderSystem::AddJacobianTriplets(double t, const Vector& q, const Vector& v,
                                            const Vector& history, Triplets& dfdq,
                                            Triplets& dfdv) const {
  CheckHistory(history);
  for (const Entry& e : entries_) {
    if (e.history_size > 0)
      e.term->AddJacobianWithHistory(t, q, v, HistoryOf(e, history), dfdq, dfdv);
    else
      e.term->AddJacobian(t, q, v, dfdq, dfdv);
  }
}

void SecondOrderSystem::Switches(double t, const Vector& q, const Vector& v, Vector& s) const {
  Switches(t, q, v, initial_history_, s);
}

void SecondOrderSystem::Switches(double t, const Vector& q, const Vector& v,
                                 const Vector& history, Vector& s) const {
  if (s.size() != n_switches_) s.resize(n_switches_);
  if (n_history_ == 0) {
    for (const auto& sw : switching_) sw.term->Switches(t, q, v, s.data() + sw.offset);
    return;
  }
  CheckHistory(history);
  for (const Switching& sw : switching_) {
    if (sw.history_size > 0)
      sw.term->SwitchesWithHistory(t, q, v, history.data() + sw.history_offset,
                                   s.data() + sw.offset);
    else
      sw.term->Switches(t, q, v, s.data() + sw.offset);
  }
}

bool SecondOrderSystem::HasScalarForm() const {
  if (n_ != 1) return false;
  for (const auto& term : terms_)
    if (!term->HasScalarForm()) return false;
  return true;
}

namespace {
// (q, v) of one dof as the one-entry vectors the Vector calls take
struct OneDofState {
  Vector q = Vector(1), v = Vector(1);
  OneDofState(double q0, double v0) {
    q[0] = q0;
    v[0] = v0;
  }
};
}  // namespace

// the one-dof form through the Vector calls, with the system's dispatch (AddForces,
// Switches): WithHistory where the term has history
double ForceTerm::AddForce1(double t, double q, double v, const double* history,
                            double f) const {
  const OneDofState x(q, v);
  Vector f1 = Vector::Constant(1, f);
  if (history != nullptr)
    AddForceWithHistory(t, x.q, x.v, history, f1);
  else
    AddForce(t, x.q, x.v, f1);
  return f1[0];
}

void ForceTerm::Switches1(double t, double q, double v, const double* history,
                          double* s) const {
  const OneDofState x(q, v);
  if (history != nullptr)
    SwitchesWithHistory(t, x.q, x.v, history, s);
  else
    Switches(t, x.q, x.v, s);
}

Vector SecondOrderSystem::Acceleration(double t, const Vector& q, const Vector& v) const {
  return Acceleration(t, q, v, initial_history_);
}

Vector SecondOrderSystem::Acceleration(double t, const Vector& q, const Vector& v,
                                       const Vector& history) const {
  Vector f;
  Force(t, q, v, history, f);
  Vector rhs = f - c_ * v - k_ * q;
  if (modal_) return rhs;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(m_);
  if (ldlt.info() == Eigen::Success) {
    Vector a = ldlt.solve(rhs);
    if (ldlt.info() == Eigen::Success) return a;
  }
  Eigen::SparseLU<SparseMatrix> lu(m_);
  RQ_VERIFY(lu.info() == Eigen::Success, "mass matrix is singular: cannot compute q''");
  return lu.solve(rhs);
}

State MakeState(int n_dof, double t0, double h) {
  State s;
  s.t0 = t0;
  s.h = h;
  s.n = 0;
  s.q = Vector::Zero(n_dof);
  s.v = Vector::Zero(n_dof);
  s.a = Vector::Zero(n_dof);
  return s;
}

void InitializeHistory(const SecondOrderSystem& sys, State& state) {
  if (state.history.size() == 0) {
    state.history = sys.InitialHistory();
    return;
  }
  if (state.history.size() != sys.HistorySize()) {
    std::ostringstream os;
    os << "state.history has " << state.history.size() << " entries, the system's force terms "
       << sys.HistorySize();
    throw InputError(os.str());
  }
}

}  // namespace rq
