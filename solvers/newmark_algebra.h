// solvers/newmark_algebra.h: the sparse linear algebra of a Newmark step (n_dof > 1): the
// form's effective matrix, the Newton matrix with the force Jacobian and their
// factorisations. private to solvers/newmark.cpp, and to the benchmark that times the
// Jacobian evaluation by itself (verification/bench_jacobian.cpp).
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <vector>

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

// the symmetry test of the factorisations: |A - A^T|_F <= 100 eps |A|_F.
bool IsSymmetric(const SparseMatrix& a);

// the same test on the values of a matrix of one fixed pattern, without forming A^T or
// A - A^T: the same sums in the same order as Eigen's norm() of those (column by column,
// rows ascending, over the union of the patterns of A and A^T), so the same answer.
class SymmetryTest {
 public:
  // for the pattern of a (compressed).
  void Build(const SparseMatrix& a);
  bool operator()(const SparseMatrix& a) const;

 private:
  struct Pair {
    int ij, ji;  // the value slots of (i, j) and (j, i) in A, -1 when not stored
  };
  std::vector<Pair> pairs_;  // the union pattern in Eigen's order
};

// SimplicialLDLT that factors on its analysis without allocating: its factorize() builds
// the permuted upper triangle P A P^T anew on every call; here it is built once per
// pattern (by the same Eigen expression, on the slot indices) and refilled in place.
class InPlaceLdlt : public Eigen::SimplicialLDLT<SparseMatrix> {
 public:
  // the analysis (the ordering, the elimination tree, the storage of L) for a's pattern.
  void Analyze(const SparseMatrix& a);
  // LDLT of a (the pattern of the last Analyze): the same arithmetic as factorize(a).
  void Factorize(const SparseMatrix& a);
  const Vector& D() const { return m_diag; }

 private:
  SparseMatrix permuted_;  // P A P^T, upper triangle
  std::vector<int> from_;  // permuted_'s value k is a's value from_[k]
};

// one factorisation: LDLT when symmetric, LU otherwise or when LDLT fails.
class NewtonFactor {
 public:
  // symmetric: IsSymmetric(a). same_pattern: a has the pattern of the previous call, so
  // that its analysis is reused (the factorisation is the same as a fresh one).
  bool Compute(const SparseMatrix& a, bool symmetric, bool same_pattern);
  bool UsesLdlt() const { return use_ldlt_; }
  // x (n) = A^-1 rhs; tmp (n) is workspace. the LDLT solve is spelled out so that it
  // does not allocate (Eigen's in-place permutation does); the LU solve allocates.
  void Solve(const Vector& rhs, Vector& x, Vector& tmp) const;

 private:
  InPlaceLdlt ldlt_;
  Vector d_;  // (n) the LDLT pivots
  Eigen::SparseLU<SparseMatrix> lu_;
  bool use_ldlt_ = false;
  bool ldlt_analysed_ = false, lu_analysed_ = false;  // for the pattern of the last call
};

// the Newton matrix A_lin - w (cq dfdq + cv dfdv) on the pattern of the terms' triplets:
// built by setFromTriplets when the pattern (the rows and columns of the triplet lists)
// changes, otherwise refilled in place: each value slot gets the sum of its triplets in
// the order of the list (the first one assigned), which is setFromTriplets' order of
// summing duplicates, so the values have the same bits.
class NewtonMatrix {
 public:
  // same_pattern: the triplets have the rows and columns of the previous call.
  void Set(const SparseMatrix& a_lin, const FormMatrix& fm, const Triplets& tq,
           const Triplets& tv, bool same_pattern);
  const SparseMatrix& matrix() const { return a_; }
  bool Symmetric() const { return symmetric_(a_); }

 private:
  SparseMatrix a_;
  std::vector<int> slot_;   // (nnz(a_lin) + |tq| + |tv|) the value slot of each triplet
  std::vector<char> first_;  // the triplet is its slot's first
  Triplets all_;
  SymmetryTest symmetric_;
};

class SparseAlgebra {
 public:
  using Vec = Vector;
  using Mat = SparseMatrix;

  SparseAlgebra(const SecondOrderSystem& sys, const FormMatrix& fm)
      : sys_(sys), fm_(fm), n_(sys.size()), tmp_(Vector::Zero(n_)) {
    a_lin_ = fm.cm * sys.mass() + fm.cc * sys.damping() + fm.ck * sys.stiffness();
    a_lin_.makeCompressed();
    lin_ok_ = lin_.Compute(a_lin_, IsSymmetric(a_lin_), false);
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
  // since the last Newton factorisation; an empty Jacobian uses the linear one. on an
  // unchanged pattern nothing is allocated here (the terms' own Jacobians and SparseLU
  // may allocate).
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
        has_jac_ && SameTriplets(tq_, fact_tq_, false) && SameTriplets(tv_, fact_tv_, false);
    newton_.Set(a_lin_, fm_, tq_, tv_, same_pattern);
    has_jac_ = true;
    fact_tq_ = tq_;
    fact_tv_ = tv_;
    jac_ok_ = jac_.Compute(newton_.matrix(), newton_.Symmetric(), same_pattern);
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
  SparseMatrix a_lin_;
  NewtonMatrix newton_;
  NewtonFactor lin_, jac_;
  bool lin_ok_ = false, jac_ok_ = false, active_ = false;
  bool has_jac_ = false;  // newton_ holds the pattern of fact_tq_, fact_tv_
  Triplets tq_, tv_, fact_tq_, fact_tv_;
  Vector tmp_;
};

}  // namespace rq::detail
