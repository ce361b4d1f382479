#include <gtest/gtest.h>

#include "core/force_terms.h"
#include "core/nonlinear_springs.h"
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

// the one-dof form of a term (ForceTerm::AddForce1, Switches1) gives the bits of its
// Vector calls; the default form of a term that has none goes through them
class LinearDashpot final : public ForceTerm {  // no one-dof form
 public:
  std::string Name() const override { return "dashpot"; }
  void AddForce(double, const Vector&, const Vector& v, Vector& f) const override {
    f[0] -= 0.7 * v[0];
  }
  int NumSwitches() const override { return 1; }
  void Switches(double, const Vector&, const Vector& v, double* s) const override { s[0] = v[0]; }
};

TEST(SecondOrderSystem, OneDofFormGivesTheBitsOfTheVectorCalls) {
  Vector omega(1), zeta(1);
  omega << 2.0;
  zeta << 0.05;
  // with the dashpot first, the constant load is not a leading constant term (Force1 adds
  // it at its place instead of starting from it)
  auto make = [&](bool dashpot) {
    SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(omega, zeta);
    if (dashpot) sys.AddForceTerm(std::make_shared<LinearDashpot>());
    sys.AddForceTerm(std::make_shared<ConstantForce>(Vector::Constant(1, 9.8)));
    sys.AddForceTerm(std::make_shared<GapSpring>(0, 5e3, 0.03));
    DeformationMap g;
    g.index = {0};
    g.weight = {0.75};
    g.size = 1;
    sys.AddForceTerm(std::make_shared<GapSpringTerm>("stop", g, 2e3, 0.01, -1, 3.0));
    sys.AddForceTerm(std::make_shared<BilinearSpringTerm>(
        "bilinear", g, SpringParameters{1e3, 20.0, 1e2, 0.5}));
    sys.AddForceTerm(std::make_shared<SupportExcitation>(
        Vector::Constant(1, -1.0), [](double t) { return std::sin(3.0 * t); }));
    return sys;
  };
  const SecondOrderSystem scalar = make(false), mixed = make(true);
  EXPECT_TRUE(scalar.HasScalarForm());
  EXPECT_FALSE(mixed.HasScalarForm());
  ASSERT_EQ(scalar.NumSwitches(), 3);
  ASSERT_EQ(mixed.NumSwitches(), 4);
  Vector q(1), v(1), f, s;
  for (double x : {-0.5, -0.02, -0.013333, 0.0, 0.01, 0.03, 0.031, 0.2, 1.0})
    for (double xd : {-2.0, 0.0, 0.3}) {
      q[0] = x;
      v[0] = xd;
      const double t = 0.1 + x;
      for (const SecondOrderSystem* sys : {&scalar, &mixed}) {
        sys->Force(t, q, v, f);
        EXPECT_EQ(sys->Force1(t, x, xd, nullptr), f[0]) << x << " " << xd;
        sys->Switches(t, q, v, s);
        double s1[4] = {0, 0, 0, 0};
        sys->Switches1(t, x, xd, nullptr, s1);
        for (int i = 0; i < sys->NumSwitches(); ++i) EXPECT_EQ(s1[i], s[i]) << x << " " << i;
      }
      // the sum by hand (an independent account of what the terms add): g, -K (x - G)
      // beyond G, the stop and the bilinear spring on d = 0.75 x, the ground acceleration,
      // the dashpot
      const double d = 0.75 * x, pen = -d - 0.01;
      double sum = 9.8;
      if (x - 0.03 > 0) sum -= 5e3 * (x - 0.03);
      if (pen > 0) sum -= 0.75 * (-1.0 * (2e3 * pen + 3.0 * -1.0 * (0.75 * xd)));
      const double fs = std::fabs(d) <= 0.02 ? 1e3 * d : (d > 0 ? 1 : -1) * (20.0 + 1e2 * (std::fabs(d) - 0.02));
      sum -= 0.75 * (fs + 0.5 * (0.75 * xd));
      sum += -1.0 * std::sin(3.0 * (0.1 + x));
      EXPECT_NEAR(scalar.Force1(0.1 + x, x, xd, nullptr), sum, 1e-12 * (1 + std::fabs(sum)));
      EXPECT_NEAR(mixed.Force1(0.1 + x, x, xd, nullptr), sum - 0.7 * xd,
                  1e-12 * (1 + std::fabs(sum)));
    }
}

}  // namespace
}  // namespace rq
