// tests/test_jacobian_allocations.cpp: the coupled Jacobians of Newmark (its Newton
// matrix: the matrix refilled in place, the symmetry test on its values, LDLT on its
// analysis), of IDA (the iteration matrix scattered into the dense or KLU matrix) and of
// CVODE (the same, for an identity mass matrix) allocate nothing once their pattern is set up: steps on a coupled nonlinear problem
// whose Jacobian changes at every iteration (so that every Newton iteration refactors)
// make no heap allocation after a warm-up. malloc is counted in this binary
// (studies/cli/allocation_counter.h; glibc, not under AddressSanitizer: the tests skip there).
// and the in-place pieces of Newmark's Newton matrix give the bits of Eigen's own
// assembly and factorisation (setFromTriplets, the norms of a - a^T, SimplicialLDLT).
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <random>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/force_terms.h"
#include "core/second_order_system.h"
#include "solvers/newmark.h"
#include "solvers/newmark_algebra.h"
#include "solvers/sundials_cvode.h"
#include "solvers/sundials_ida.h"

#include "studies/cli/allocation_counter.h"  // g_count_allocations, g_allocations

namespace rq {
namespace {

constexpr double kPi = 3.14159265358979323846;

// a hardening link between dofs a and b: f_a = -k d^3, f_b = +k d^3 with d = x_a - x_b,
// x = q (a spring) or v (a damper); its Jacobian 3 k d^2 [-1 1; 1 -1] is symmetric and
// changes with the state.
class CubicLink final : public ForceTerm {
 public:
  CubicLink(int a, int b, double k, bool damper) : a_(a), b_(b), k_(k), damper_(damper) {}
  std::string Name() const override { return damper_ ? "cubic damper" : "cubic spring"; }
  void AddForce(double, const Vector& q, const Vector& v, Vector& f) const override {
    const Vector& x = damper_ ? v : q;
    const double d = x[a_] - x[b_], g = k_ * d * d * d;
    f[a_] -= g;
    f[b_] += g;
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector& q, const Vector& v, Triplets& dfdq,
                   Triplets& dfdv) const override {
    const Vector& x = damper_ ? v : q;
    const double d = x[a_] - x[b_], j = 3.0 * k_ * d * d;
    Triplets& t = damper_ ? dfdv : dfdq;
    t.emplace_back(a_, a_, -j);
    t.emplace_back(a_, b_, j);
    t.emplace_back(b_, a_, j);
    t.emplace_back(b_, b_, -j);
  }

 private:
  int a_, b_;
  double k_;
  bool damper_;
};

// three modes (1, 2, 3 Hz) linked 0-1 and 1-2 by springs and 1-2 by a damper: dof 1's
// diagonal entry is the sum of two terms' triplets (a duplicate), dfdq and dfdv are both
// set, and every Jacobian differs from the last.
[[maybe_unused]] SecondOrderSystem LinkedModes() {
  Vector omega(3), zeta(3);
  omega << 2.0 * kPi, 4.0 * kPi, 6.0 * kPi;
  zeta << 0.02, 0.02, 0.02;
  SecondOrderSystem s = SecondOrderSystem::ModalDiagonal(omega, zeta);
  s.AddForceTerm(std::make_shared<CubicLink>(0, 1, 4e3, false));
  s.AddForceTerm(std::make_shared<CubicLink>(1, 2, 2e3, false));
  s.AddForceTerm(std::make_shared<CubicLink>(1, 2, 50.0, true));
  Vector g(3);
  g << 1.0, -2.0, 0.5;
  s.AddForceTerm(std::make_shared<ConstantForce>(g));
  return s;
}

[[maybe_unused]] State Start(double h) {
  State s = MakeState(3, 0.0, h);
  s.q << 0.1, -0.05, 0.08;
  s.v << 0.0, 0.3, -0.2;
  return s;
}

[[maybe_unused]] bool MallocCounted() {
  auto* probe = new std::vector<int>(100);
  g_allocations = 0;
  g_count_allocations = true;
  auto* counted = new std::vector<int>(100);
  g_count_allocations = false;
  delete counted;
  delete probe;
  const bool seen = g_allocations.load() > 0;
  g_allocations = 0;
  return seen;
}

// allocations in steps k0 .. k0 + steps of integ after the warm-up to k0.
[[maybe_unused]] long CountAllocations(Integrator& integ, const SecondOrderSystem& sys, State& s, int64_t k0,
                      int64_t steps, IntegratorStats& counted) {
  integ.Initialize(sys, s);
  integ.AdvanceTo(s, k0);  // the patterns, workspaces and first factorisations set up
  const IntegratorStats before = integ.stats();
  g_allocations = 0;
  g_count_allocations = true;
  integ.AdvanceTo(s, k0 + steps);
  g_count_allocations = false;
  counted = integ.stats();
  counted.steps -= before.steps;
  counted.iterations -= before.iterations;
  counted.jacobian_evals -= before.jacobian_evals;
  return g_allocations.load();
}

// random triplets on a fixed random pattern (with duplicates), new values at each call.
struct RandomTriplets {
  explicit RandomTriplets(int n, int count, unsigned seed) : rng(seed) {
    std::uniform_int_distribution<int> idx(0, n - 1);
    for (int k = 0; k < count; ++k) {
      const int r = idx(rng), c = idx(rng);
      rows.push_back(r);
      cols.push_back(c);
      rows.push_back(c);  // the mirror entry, for a matrix that can be symmetric
      cols.push_back(r);
    }
  }
  // symmetric: mirror pairs get the same value
  Triplets Next(bool symmetric) {
    std::uniform_real_distribution<double> val(-1.0, 1.0);
    Triplets t;
    for (size_t k = 0; k < rows.size(); k += 2) {
      const double x = val(rng);
      t.emplace_back(rows[k], cols[k], x);
      t.emplace_back(rows[k + 1], cols[k + 1], symmetric ? x : val(rng));
    }
    return t;
  }
  std::mt19937 rng;
  std::vector<int> rows, cols;
};

bool SameBits(const double* a, const double* b, Eigen::Index n) {
  return std::memcmp(a, b, static_cast<size_t>(n) * sizeof(double)) == 0;
}

TEST(JacobianAllocations, NewtonMatrixRefillHasTheBitsOfSetFromTriplets) {
  const int n = 40;
  Vector diag(n);
  for (int i = 0; i < n; ++i) diag[i] = 10.0 + i;
  SparseMatrix a_lin(n, n);
  Triplets lt;
  for (int i = 0; i < n; ++i) lt.emplace_back(i, i, diag[i]);
  for (int i = 0; i + 1 < n; ++i) {
    lt.emplace_back(i, i + 1, -1.0 / 3.0);
    lt.emplace_back(i + 1, i, -1.0 / 3.0);
  }
  a_lin.setFromTriplets(lt.begin(), lt.end());
  const detail::FormMatrix fm{1.0, 0.1, 0.01, 0.95, 1.0 / 7.0, 0.3};
  RandomTriplets gq(n, 150, 1), gv(n, 90, 2);
  detail::NewtonMatrix nm;
  detail::InPlaceLdlt mine;
  for (int call = 0; call < 6; ++call) {
    const bool symmetric = call % 2 == 0;
    const Triplets tq = gq.Next(symmetric), tv = gv.Next(symmetric);
    nm.Set(a_lin, fm, tq, tv, call > 0);
    // the assembly Newmark made before: a_lin's entries, then the scaled triplets
    Triplets all;
    for (int j = 0; j < n; ++j)
      for (SparseMatrix::InnerIterator it(a_lin, j); it; ++it)
        all.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
    for (const Triplet& e : tq) all.emplace_back(e.row(), e.col(), -fm.w * fm.cq * e.value());
    for (const Triplet& e : tv) all.emplace_back(e.row(), e.col(), -fm.w * fm.cv * e.value());
    SparseMatrix ref(n, n);
    ref.setFromTriplets(all.begin(), all.end());
    ASSERT_EQ(nm.matrix().nonZeros(), ref.nonZeros());
    EXPECT_TRUE(SameBits(nm.matrix().valuePtr(), ref.valuePtr(), ref.nonZeros())) << call;
    EXPECT_EQ(nm.Symmetric(), detail::IsSymmetric(ref)) << call;
    EXPECT_EQ(nm.Symmetric(), symmetric) << call;
    if (!symmetric) continue;
    // LDLT on the analysis of the first call against Eigen's compute
    Eigen::SimplicialLDLT<SparseMatrix> eigen(ref);
    if (call == 0) mine.Analyze(nm.matrix());
    mine.Factorize(nm.matrix());
    ASSERT_EQ(eigen.info(), mine.info());
    const Vector d = eigen.vectorD();
    EXPECT_TRUE(SameBits(d.data(), mine.D().data(), n)) << call;
    const SparseMatrix le = eigen.matrixL(), lm = mine.matrixL();
    ASSERT_EQ(le.nonZeros(), lm.nonZeros());
    EXPECT_TRUE(SameBits(le.valuePtr(), lm.valuePtr(), le.nonZeros())) << call;
  }
}

TEST(JacobianAllocations, NewmarkRefactorsTheCoupledNewtonMatrixWithoutAllocating) {
#ifndef RQ_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted here (AddressSanitizer owns it, or not glibc)";
#else
  if (!MallocCounted()) GTEST_SKIP() << "malloc is not interposed";
  const SecondOrderSystem sys = LinkedModes();
  for (NewmarkForm form : {NewmarkForm::kTotal, NewmarkForm::kIncremental,
                           NewmarkForm::kAcceleration}) {
    SCOPED_TRACE(ToString(form));
    NewmarkOptions o = NewmarkOptions::HHT(-0.05);
    o.form = form;
    o.force_rtol = 1e-12;
    Newmark nm(o);
    State s = Start(1e-3);
    IntegratorStats st;
    const long count = CountAllocations(nm, sys, s, 20, 500, st);
    std::printf("[ allocs   ] newmark %-12s %ld allocations in %lld steps, %lld Jacobians\n",
                ToString(form).c_str(), count, static_cast<long long>(st.steps),
                static_cast<long long>(st.jacobian_evals));
    // Newton with the Jacobian at every iteration, more than one iteration per step:
    // the matrix was refilled and refactored at every one
    EXPECT_EQ(st.jacobian_evals, st.iterations);
    EXPECT_GT(st.iterations, st.steps);
    EXPECT_EQ(count, 0);
  }
#endif
}

TEST(JacobianAllocations, IdaFormsTheCoupledIterationMatrixWithoutAllocating) {
#ifndef RQ_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted here (AddressSanitizer owns it, or not glibc)";
#else
  if (!MallocCounted()) GTEST_SKIP() << "malloc is not interposed";
  const SecondOrderSystem sys = LinkedModes();
  for (bool sparse : {false, true}) {
    SCOPED_TRACE(sparse ? "KLU" : "dense");
    Ida ida(IdaOptions{.sparse = sparse, .rtol = 1e-9, .atol = 1e-11});
    State s = Start(1e-3);
    IntegratorStats st;
    const long count = CountAllocations(ida, sys, s, 50, 1000, st);
    std::printf("[ allocs   ] ida %-6s %ld allocations in 1000 grid steps (%lld internal, %lld "
                "Jacobians)\n",
                sparse ? "KLU" : "dense", count, static_cast<long long>(st.steps),
                static_cast<long long>(st.jacobian_evals));
    EXPECT_GT(st.jacobian_evals, 0);
    EXPECT_EQ(count, 0);
  }
#endif
}

TEST(JacobianAllocations, CvodeFormsTheCoupledJacobianWithoutAllocating) {
#ifndef RQ_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted here (AddressSanitizer owns it, or not glibc)";
#else
  if (!MallocCounted()) GTEST_SKIP() << "malloc is not interposed";
  const SecondOrderSystem sys = LinkedModes();
  for (bool sparse : {false, true}) {
    SCOPED_TRACE(sparse ? "KLU" : "dense");
    Cvode cvode(CvodeOptions{.sparse = sparse, .rtol = 1e-9, .atol = 1e-11});
    State s = Start(1e-3);
    IntegratorStats st;
    const long count = CountAllocations(cvode, sys, s, 50, 1000, st);
    std::printf("[ allocs   ] cvode %-6s %ld allocations in 1000 grid steps (%lld internal, %lld "
                "Jacobians)\n",
                sparse ? "KLU" : "dense", count, static_cast<long long>(st.steps),
                static_cast<long long>(st.jacobian_evals));
    EXPECT_GT(st.jacobian_evals, 0);
    EXPECT_EQ(count, 0);
  }
#endif
}

}  // namespace
}  // namespace rq
