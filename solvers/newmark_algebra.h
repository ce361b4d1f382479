// solvers/newmark_algebra.h: the sparse linear algebra of a Newmark step (n_dof > 1): the
// form's effective matrix, the Newton matrix with the force Jacobian and their
// factorisations. private to solvers/newmark.cpp, and to the benchmark that times the
// Jacobian evaluation by itself (verification/bench_jacobian.cpp).
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cmath>
#include <limits>

#include "core/second_order_system.h"
#include "solvers/newmark.h"

namespace rq::detail {

// the form's effective matrix is cm M + cc C + ck K; the Newton matrix subtracts
// w (cq dfdq + cv dfdv), w = 1 + alpha.
struct FormMatrix {
  double cm, cc, ck;  // linear part
  double w, cq, cv;   // Jacobian part
};

// the form's coefficients for step h.
inline FormMatrix MakeFormMatrix(const NewmarkOptions& o, double h) {
  const double w = 1.0 + o.alpha;
  if (o.form == NewmarkForm::kAcceleration)
    return {1.0, w * o.gamma * h, w * o.beta * h * h, w, o.beta * h * h, o.gamma * h};
  const double a0 = 1.0 / (o.beta * h * h), a1 = o.gamma / (o.beta * h);
  return {a0, w * a1, w, w, 1.0, a1};
}

// the Jacobian triplets of every term, into lists that keep their capacity
// (SecondOrderSystem::ForceJacobian builds new lists and matrices on every call).
inline void CollectJacobian(const SecondOrderSystem& sys, double t, const Vector& q,
                            const Vector& v, const Vector& history, Triplets& tq, Triplets& tv) {
  tq.clear();
  tv.clear();
  sys.AddJacobianTriplets(t, q, v, history, tq, tv);
}

inline bool SameTriplets(const Triplets& a, const Triplets& b, bool compare_values) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].row() != b[i].row() || a[i].col() != b[i].col()) return false;
    if (compare_values && a[i].value() != b[i].value()) return false;
  }
  return true;
}

// one factorisation: LDLT when symmetric, LU otherwise or when LDLT fails.
class NewtonFactor {
 public:
  bool Compute(const SparseMatrix& a, bool same_pattern) {
    const SparseMatrix at = a.transpose();
    const bool symmetric =
        (a - at).norm() <= 100.0 * std::numeric_limits<double>::epsilon() * a.norm();
    if (symmetric) {
      if (same_pattern && ldlt_ok_)
        ldlt_.factorize(a);
      else
        ldlt_.compute(a);
      if (ldlt_.info() == Eigen::Success) {
        d_ = ldlt_.vectorD();  // a copy: vectorD() returns by value
        if ((d_.array() != 0.0).all() && d_.allFinite()) {
          ldlt_ok_ = true;
          use_ldlt_ = true;
          return true;
        }
      }
    }
    ldlt_ok_ = false;
    use_ldlt_ = false;
    lu_.compute(a);
    return lu_.info() == Eigen::Success;
  }
  bool UsesLdlt() const { return use_ldlt_; }
  // x (n) = A^-1 rhs; tmp (n) is workspace. the LDLT solve is spelled out so that it
  // does not allocate (Eigen's in-place permutation does).
  void Solve(const Vector& rhs, Vector& x, Vector& tmp) const {
    if (!use_ldlt_) {
      x = lu_.solve(rhs);
      return;
    }
    if (ldlt_.permutationP().size() > 0)
      tmp = ldlt_.permutationP() * rhs;
    else
      tmp = rhs;
    ldlt_.matrixL().solveInPlace(tmp);
    tmp.array() /= d_.array();
    ldlt_.matrixU().solveInPlace(tmp);
    if (ldlt_.permutationPinv().size() > 0)
      x = ldlt_.permutationPinv() * tmp;
    else
      x = tmp;
  }

 private:
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  Vector d_;  // (n) the LDLT pivots
  Eigen::SparseLU<SparseMatrix> lu_;
  bool use_ldlt_ = false, ldlt_ok_ = false;
};

class SparseAlgebra {
 public:
  using Vec = Vector;
  using Mat = SparseMatrix;

  SparseAlgebra(const SecondOrderSystem& sys, const FormMatrix& fm)
      : sys_(sys), fm_(fm), n_(sys.size()), tmp_(Vector::Zero(n_)) {
    a_lin_ = fm.cm * sys.mass() + fm.cc * sys.damping() + fm.ck * sys.stiffness();
    a_lin_.makeCompressed();
    lin_ok_ = lin_.Compute(a_lin_, false);
    tq_.reserve(16);
    tv_.reserve(16);
  }
  bool LinearIsRegular() const { return lin_ok_; }
  const SparseMatrix& M() const { return sys_.mass(); }
  const SparseMatrix& C() const { return sys_.damping(); }
  const SparseMatrix& K() const { return sys_.stiffness(); }
  void Resize(Vector& x) const { x = Vector::Zero(n_); }

  void Force(double t, const Vector& q, const Vector& v, const Vector& history, Vector& f) {
    sys_.Force(t, q, v, history, f);
  }

  // J_x at (t, q, v). refactors only when the Jacobian's pattern or values changed
  // since the last Newton factorisation; an empty Jacobian uses the linear one.
  bool Jacobian(double t, const Vector& q, const Vector& v, const Vector& history) {
    CollectJacobian(sys_, t, q, v, history, tq_, tv_);
    if (tq_.empty() && tv_.empty()) {
      active_ = false;
      return true;
    }
    active_ = true;
    if (jac_ok_ && SameTriplets(tq_, fact_tq_, true) && SameTriplets(tv_, fact_tv_, true))
      return true;
    const bool same_pattern =
        jac_ok_ && SameTriplets(tq_, fact_tq_, false) && SameTriplets(tv_, fact_tv_, false);
    Triplets all;
    all.reserve(static_cast<size_t>(a_lin_.nonZeros()) + tq_.size() + tv_.size());
    for (int j = 0; j < a_lin_.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(a_lin_, j); it; ++it)
        all.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
    for (const Triplet& e : tq_) all.emplace_back(e.row(), e.col(), -fm_.w * fm_.cq * e.value());
    for (const Triplet& e : tv_) all.emplace_back(e.row(), e.col(), -fm_.w * fm_.cv * e.value());
    a_jac_.resize(n_, n_);
    a_jac_.setFromTriplets(all.begin(), all.end());
    fact_tq_ = tq_;
    fact_tv_ = tv_;
    jac_ok_ = jac_.Compute(a_jac_, same_pattern);
    return jac_ok_;
  }
  bool HasJacobian() const { return active_; }
  // the Newton matrix of the last Jacobian is factored by LDLT (symmetric), not LU.
  bool UsesLdlt() const { return jac_.UsesLdlt(); }
  void MulJ(const Vector& x, Vector& out) const {
    out.setZero();
    if (!active_) return;
    for (const Triplet& e : tq_) out[e.row()] += fm_.cq * e.value() * x[e.col()];
    for (const Triplet& e : tv_) out[e.row()] += fm_.cv * e.value() * x[e.col()];
  }
  void Solve(const Vector& rhs, Vector& x) { (active_ ? jac_ : lin_).Solve(rhs, x, tmp_); }

 private:
  const SecondOrderSystem& sys_;
  FormMatrix fm_;
  int n_;
  SparseMatrix a_lin_, a_jac_;
  NewtonFactor lin_, jac_;
  bool lin_ok_ = false, jac_ok_ = false, active_ = false;
  Triplets tq_, tv_, fact_tq_, fact_tv_;
  Vector tmp_;
};

}  // namespace rq::detail
