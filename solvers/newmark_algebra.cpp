#include "solvers/newmark_algebra.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/verify.h"

namespace rq::detail {

namespace {

constexpr double kSymmetryTolerance = 100.0 * std::numeric_limits<double>::epsilon();

// a copy of a's pattern whose value k is k (exact in a double).
SparseMatrix SlotIndices(const SparseMatrix& a) {
  RQ_VERIFY(a.isCompressed(), "newmark: the Newton matrix is not compressed");
  SparseMatrix idx = a;
  for (Eigen::Index k = 0; k < idx.nonZeros(); ++k) idx.valuePtr()[k] = static_cast<double>(k);
  return idx;
}

}  // namespace

bool IsSymmetric(const SparseMatrix& a) {
  const SparseMatrix at = a.transpose();
  return (a - at).norm() <= kSymmetryTolerance * a.norm();
}

void SymmetryTest::Build(const SparseMatrix& a) {
  const SparseMatrix idx = SlotIndices(a);
  const SparseMatrix idxt = idx.transpose();
  pairs_.clear();
  pairs_.reserve(static_cast<size_t>(2 * idx.nonZeros()));
  // the merge of Eigen's iterator over the sparse difference a - a^T
  for (Eigen::Index j = 0; j < idx.outerSize(); ++j) {
    SparseMatrix::InnerIterator p(idx, j), q(idxt, j);
    while (p || q) {
      if (p && q && p.row() == q.row()) {
        pairs_.push_back({static_cast<int>(p.value()), static_cast<int>(q.value())});
        ++p;
        ++q;
      } else if (p && (!q || p.row() < q.row())) {
        pairs_.push_back({static_cast<int>(p.value()), -1});
        ++p;
      } else {
        pairs_.push_back({-1, static_cast<int>(q.value())});
        ++q;
      }
    }
  }
}

bool SymmetryTest::operator()(const SparseMatrix& a) const {
  const double* v = a.valuePtr();
  // (a - a^T).norm(): entries of one side only are a - 0 and 0 - a^T, as in Eigen
  double diff = 0.0;
  for (const Pair& p : pairs_) {
    const double d = p.ij >= 0 && p.ji >= 0 ? v[p.ij] - v[p.ji]
                     : p.ij >= 0                ? v[p.ij] - 0.0
                                                   : 0.0 - v[p.ji];
    diff += d * d;
  }
  double norm = 0.0;
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) norm += v[k] * v[k];
  return std::sqrt(diff) <= kSymmetryTolerance * std::sqrt(norm);
}

void InPlaceLdlt::Analyze(const SparseMatrix& a) {
  analyzePattern(a);
  // what SimplicialCholeskyBase::factorize builds on each call, on the slot indices
  const SparseMatrix idx = SlotIndices(a);
  permuted_.resize(a.rows(), a.cols());
  permuted_.selfadjointView<Eigen::Upper>() = idx.selfadjointView<Eigen::Lower>().twistedBy(m_P);
  RQ_VERIFY(permuted_.isCompressed(), "newmark: the permuted LDLT matrix is not compressed");
  from_.resize(static_cast<size_t>(permuted_.nonZeros()));
  for (size_t k = 0; k < from_.size(); ++k) from_[k] = static_cast<int>(permuted_.valuePtr()[k]);
}

void InPlaceLdlt::Factorize(const SparseMatrix& a) {
  const double* src = a.valuePtr();
  double* dst = permuted_.valuePtr();
  for (size_t k = 0; k < from_.size(); ++k) dst[k] = src[from_[k]];
  factorize_preordered<true>(permuted_);
}

bool NewtonFactor::Compute(const SparseMatrix& a, bool symmetric, bool same_pattern) {
  if (!same_pattern) ldlt_analysed_ = lu_analysed_ = false;
  if (symmetric) {
    if (!ldlt_analysed_) {
      ldlt_.Analyze(a);
      ldlt_analysed_ = true;
    }
    ldlt_.Factorize(a);
    if (ldlt_.info() == Eigen::Success) {
      d_ = ldlt_.D();
      if ((d_.array() != 0.0).all() && d_.allFinite()) {
        use_ldlt_ = true;
        return true;
      }
    }
  }
  use_ldlt_ = false;
  // SparseLU's analysis depends on the pattern only: analyzePattern + factorize on it is
  // compute(a). factorize allocates its work vectors on every call.
  if (!lu_analysed_) {
    lu_.analyzePattern(a);
    lu_analysed_ = true;
  }
  lu_.factorize(a);
  return lu_.info() == Eigen::Success;
}

void NewtonFactor::Solve(const Vector& rhs, Vector& x, Vector& tmp) const {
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

void NewtonMatrix::Set(const SparseMatrix& a_lin, const FormMatrix& fm, const Triplets& tq,
                       const Triplets& tv, bool same_pattern) {
  const double sq = -fm.w * fm.cq, sv = -fm.w * fm.cv;
  if (same_pattern) {
    double* value = a_.valuePtr();
    size_t k = 0;
    const auto put = [&](double x) {
      const int s = slot_[k];
      if (first_[k])
        value[s] = x;
      else
        value[s] += x;
      ++k;
    };
    const double* lin = a_lin.valuePtr();
    for (Eigen::Index i = 0; i < a_lin.nonZeros(); ++i) put(lin[i]);
    for (const Triplet& e : tq) put(sq * e.value());
    for (const Triplet& e : tv) put(sv * e.value());
    return;
  }
  all_.clear();
  all_.reserve(static_cast<size_t>(a_lin.nonZeros()) + tq.size() + tv.size());
  for (int j = 0; j < a_lin.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(a_lin, j); it; ++it)
      all_.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
  for (const Triplet& e : tq) all_.emplace_back(e.row(), e.col(), sq * e.value());
  for (const Triplet& e : tv) all_.emplace_back(e.row(), e.col(), sv * e.value());
  a_.resize(a_lin.rows(), a_lin.cols());
  a_.setFromTriplets(all_.begin(), all_.end());
  // each triplet's slot, and whether it is the first of its slot in the list
  slot_.resize(all_.size());
  first_.assign(all_.size(), 0);
  std::vector<char> seen(static_cast<size_t>(a_.nonZeros()), 0);
  const int* outer = a_.outerIndexPtr();
  const int* inner = a_.innerIndexPtr();
  for (size_t k = 0; k < all_.size(); ++k) {
    const int c = all_[k].col(), r = all_[k].row();
    const int* s = std::lower_bound(inner + outer[c], inner + outer[c + 1], r);
    RQ_VERIFY(s != inner + outer[c + 1] && *s == r, "newmark: a triplet has no slot");
    const int slot = static_cast<int>(s - inner);
    slot_[k] = slot;
    first_[k] = !seen[static_cast<size_t>(slot)];
    seen[static_cast<size_t>(slot)] = 1;
  }
  symmetric_.Build(a_);
}

}  // namespace rq::detail
