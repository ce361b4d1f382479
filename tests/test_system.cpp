#include <gtest/gtest.h>

#include "core/force_terms.h"
#include "core/second_order_system.h"

namespace rq {
namespace {

TEST(SecondOrderSystem, ModalDiagonalHasUnitMassAndOmegaSquaredStiffness) {
  Vector omega(2), zeta(2);
  omega << 2.0, 3.0;
  zeta << 0.1, 0.0;
  const SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(omega, zeta);
  EXPECT_TRUE(sys.is_modal());
  EXPECT_DOUBLE_EQ(sys.mass().coeff(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(sys.stiffness().coeff(1, 1), 9.0);
  EXPECT_DOUBLE_EQ(sys.damping().coeff(0, 0), 2.0 * 0.1 * 2.0);
  EXPECT_DOUBLE_EQ(sys.damping().coeff(1, 1), 0.0);
}

TEST(SecondOrderSystem, GapSpringActsOnlyBeyondTheGapAndItsJacobianMatchesDifferences) {
  Vector omega(1), zeta(1);
  omega << 1.0;
  zeta << 0.0;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(omega, zeta);
  sys.AddForceTerm(std::make_shared<ConstantForce>(Vector::Constant(1, 9.8)));
  sys.AddForceTerm(std::make_shared<GapSpring>(0, 5e3, 0.03));
  Vector q(1), v = Vector::Zero(1), f;
  q << 0.02;
  sys.Force(0.0, q, v, f);
  EXPECT_DOUBLE_EQ(f[0], 9.8);
  q << 0.05;
  sys.Force(0.0, q, v, f);
  EXPECT_NEAR(f[0], 9.8 - 5e3 * 0.02, 1e-12);
  // finite-difference check of df/dq inside contact
  SparseMatrix dq, dv;
  sys.ForceJacobian(0.0, q, v, dq, dv);
  const double eps = 1e-7;
  Vector f1, f2, qp = q, qm = q;
  qp[0] += eps;
  qm[0] -= eps;
  sys.Force(0.0, qp, v, f1);
  sys.Force(0.0, qm, v, f2);
  EXPECT_NEAR(dq.coeff(0, 0), (f1[0] - f2[0]) / (2 * eps), 1e-4);
  Vector s;
  sys.Switches(0.0, q, v, s);
  ASSERT_EQ(s.size(), 1);
  EXPECT_NEAR(s[0], 0.02, 1e-15);
}

TEST(SecondOrderSystem, AccelerationSolvesTheGeneralForm) {
  SparseMatrix m(2, 2), c(2, 2), k(2, 2);
  m.insert(0, 0) = 2.0;
  m.insert(1, 1) = 4.0;
  k.insert(0, 0) = 6.0;
  k.insert(0, 1) = -2.0;
  k.insert(1, 0) = -2.0;
  k.insert(1, 1) = 2.0;
  SecondOrderSystem sys(m, c, k);
  Vector q(2), v = Vector::Zero(2);
  q << 1.0, 0.0;
  const Vector a = sys.Acceleration(0.0, q, v);
  EXPECT_NEAR(a[0], -3.0, 1e-14);
  EXPECT_NEAR(a[1], 0.5, 1e-14);
}

}  // namespace
}  // namespace rq
