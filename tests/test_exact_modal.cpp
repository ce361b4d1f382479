// the exact modal integrator (seed §5.2) against closed forms: the transfer
// coefficients by quadrature of the closed-form impulse response, polynomial forcing
// of degree <= m reproduced to round-off, observed orders, non-diagonal modal
// damping against a matrix exponential, tiny steps, failures and events.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <vector>

#include "core/force_terms.h"
#include "solvers/exact_modal.h"
#include "solvers/modal_transfer.h"
#include "studies/sdof_study.h"
#include "verification/sdof_reference.h"

namespace rq {
namespace {

using LD = long double;

// ---- closed-form impulse response g (g'' + c g' + k g = 0, g(0) = 0, g'(0) = 1) ----
struct Impulse {
  LD c, k;
  LD g(LD t) const {
    if (k == 0) return c == 0 ? t : -std::expm1(-c * t) / c;
    const LD a = c / 2, lam = k - a * a;
    if (lam > 0) {
      const LD wd = std::sqrt(lam);
      return std::exp(-a * t) * std::sin(wd * t) / wd;
    }
    if (lam == 0) return t * std::exp(-a * t);
    const LD s = std::sqrt(-lam);
    return std::exp(-a * t) * std::sinh(s * t) / s;
  }
  LD dg(LD t) const {
    if (k == 0) return c == 0 ? 1 : std::exp(-c * t);
    const LD a = c / 2, lam = k - a * a;
    if (lam > 0) {
      const LD wd = std::sqrt(lam);
      return std::exp(-a * t) * (std::cos(wd * t) - a * std::sin(wd * t) / wd);
    }
    if (lam == 0) return std::exp(-a * t) * (1 - a * t);
    const LD s = std::sqrt(-lam);
    return std::exp(-a * t) * (std::cosh(s * t) - a * std::sinh(s * t) / s);
  }
  LD ddg(LD t) const { return -c * dg(t) - k * g(t); }
};

// 20-point Gauss-Legendre on [0, 1] in long double (Newton on P_20).
struct Gauss {
  std::vector<LD> x, w;
  Gauss() {
    const int n = 20;
    const LD pi = 3.141592653589793238462643383279502884L;
    for (int i = 1; i <= n; ++i) {
      LD z = std::cos(pi * (i - 0.25L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        LD p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const LD p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const LD dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-21L) break;
      }
      x.push_back((1 - z) / 2);
      w.push_back(1 / ((1 - z * z) * dp * dp));
    }
  }
  template <class F>
  LD Integrate(F f, LD a, LD b, int panels) const {
    LD sum = 0;
    const LD hp = (b - a) / panels;
    for (int p = 0; p < panels; ++p)
      for (size_t i = 0; i < x.size(); ++i) sum += w[i] * hp * f(a + hp * (p + x[i]));
    return sum;
  }
};

void ExpectRel(double got, LD want, double rel, const char* what, double wh) {
  if (want == 0) {
    EXPECT_EQ(got, 0.0) << what << " at omega h = " << wh;
    return;
  }
  EXPECT_LE(std::fabs((LD(got) - want) / want), rel)
      << what << " at omega h = " << wh << ": got " << got << ", want " << double(want);
}

struct ModeCase {
  const char* name;
  double omega;  // rad/s
  double zeta;   // k = omega^2, c = 2 zeta omega; omega = 0 with c given below
  double c_rigid;
};

class TransferTest : public ::testing::TestWithParam<ModeCase> {};

TEST_P(TransferTest, CoefficientsMatchQuadratureOfTheClosedForm) {
  const ModeCase mc = GetParam();
  const Gauss gauss;
  for (double wh : {1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0, 3.0, 10.0}) {
    const double h = (mc.omega > 0 ? wh / mc.omega : wh / std::max(mc.c_rigid, 1.0));
    const double k = mc.omega * mc.omega;
    const double c = mc.omega > 0 ? 2 * mc.zeta * mc.omega : mc.c_rigid;
    const Impulse g{c, k};
    const ModalTransfer t = ComputeModalTransfer(c, k, h);
    const int panels = 1 + static_cast<int>(2 * h * (std::fabs(c) + std::sqrt(k)));
    const LD H = h;
    // transfer coefficients are rounded to double after a long double computation and
    // at most ~5 halvings at omega h = 10: a few 1e-16 relative. the quadrature is
    // good to ~1e-18. 2e-15 leaves room for the doubling's growth of rounding.
    const double tol = 2e-15;
    ExpectRel(t.ezv, g.g(H), tol, "ezv", wh);
    ExpectRel(t.evz, -LD(k) * g.g(H), tol, "evz", wh);
    ExpectRel(t.ezz, -LD(k) * gauss.Integrate([&](LD s) { return g.g(s); }, 0, H, panels), tol,
              "ezz", wh);
    ExpectRel(t.evv, gauss.Integrate([&](LD s) { return g.ddg(s); }, 0, H, panels), tol, "evv",
              wh);
    for (int j = 0; j <= 3; ++j) {
      const LD gz = gauss.Integrate(
          [&](LD s) { return g.g(H - s) * std::pow(s / H, LD(j)); }, 0, H, panels);
      const LD gv = gauss.Integrate(
          [&](LD s) { return g.dg(H - s) * std::pow(s / H, LD(j)); }, 0, H, panels);
      ExpectRel(t.gz[j], gz, tol, "gz", wh);
      ExpectRel(t.gv[j], gv, tol, "gv", wh);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    ModeTypes, TransferTest,
    ::testing::Values(ModeCase{"underdamped", 2.0, 0.1, 0}, ModeCase{"critical", 2.0, 1.0, 0},
                      ModeCase{"overdamped", 2.0, 3.0, 0}, ModeCase{"undamped", 2.0, 0.0, 0},
                      ModeCase{"rigid_damped", 0.0, 0.0, 0.7},
                      ModeCase{"rigid_free", 0.0, 0.0, 0.0}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- polynomial forcing: the interpolant is exact, so is the step ----

class TimePolynomialForce final : public ForceTerm {
 public:
  explicit TimePolynomialForce(std::vector<double> b) : b_(std::move(b)) {}
  std::string Name() const override { return "poly"; }
  void AddForce(double t, const Vector&, const Vector&, Vector& f) const override {
    double p = 0;
    for (size_t j = b_.size(); j-- > 0;) p = p * t + b_[j];
    f[0] += p;
  }
  bool HasJacobian() const override { return true; }

 private:
  std::vector<double> b_;
};

// z(t) for z'' + c z' + k z = sum b_j t^j, z(0) = z0, z'(0) = v0: polynomial
// particular solution plus the closed-form homogeneous part.
LD PolyExact(LD c, LD k, const std::vector<double>& b, LD z0, LD v0, LD t) {
  const int d = static_cast<int>(b.size()) - 1;
  if (k == 0 && c == 0) {
    LD z = z0 + v0 * t;
    for (int j = 0; j <= d; ++j) z += b[j] * std::pow(t, LD(j + 2)) / ((j + 1) * (j + 2));
    return z;
  }
  // k p_j + c (j+1) p_{j+1} + (j+2)(j+1) p_{j+2} = b_j
  std::vector<LD> p(d + 3, 0);
  for (int j = d; j >= 0; --j)
    p[j] = (b[j] - c * (j + 1) * p[j + 1] - LD(j + 2) * (j + 1) * p[j + 2]) / k;
  LD P0 = p[0], dP0 = p[1], Pt = 0;
  for (int j = d; j >= 0; --j) Pt = Pt * t + p[j];
  const Impulse g{c, k};
  const LD y0 = z0 - P0, y1 = v0 - dP0;
  // homogeneous: y = y0 (g' + c g) + y1 g
  return Pt + y0 * (g.dg(t) + c * g.g(t)) + y1 * g.g(t);
}

TEST(ExactModal, PolynomialForcingOfDegreeUpToMIsExactForEveryModeType) {
  const std::vector<std::pair<double, double>> modes = {
      {2.0, 0.1}, {2.0, 1.0}, {2.0, 3.0}, {2.0, 0.0}, {0.0, 0.0}};
  const std::vector<double> b_all = {1.5, -0.8, 0.3, -0.05};
  for (int m = 0; m <= 3; ++m) {
    for (int d = 0; d <= m; ++d) {
      const std::vector<double> b(b_all.begin(), b_all.begin() + d + 1);
      for (auto [omega, zeta] : modes) {
        for (double h : {0.01, 0.5}) {
          Vector om(1), ze(1);
          om << omega;
          ze << zeta;
          SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(om, ze);
          sys.AddForceTerm(std::make_shared<TimePolynomialForce>(b));
          ExactModalOptions opt;
          opt.degree = m;
          ExactModal ex(opt);
          State s = MakeState(1, 0.0, h);
          s.q[0] = 0.3;
          s.v[0] = -0.2;
          ex.Initialize(sys, s);
          const int steps = static_cast<int>(std::lround(5.0 / h));
          double max_err = 0, scale = 1e-300;
          for (int n = 1; n <= steps; ++n) {
            ex.AdvanceTo(s, n);
            const LD ref = PolyExact(2 * zeta * omega, omega * omega, b, 0.3, -0.2, s.time());
            max_err = std::max(max_err, double(std::fabs(s.q[0] - ref)));
            scale = std::max(scale, double(std::fabs(ref)));
          }
          // round-off only: ~steps x 1e-16 relative, 1e-12 leaves a margin of 20 at 500 steps
          EXPECT_LE(max_err, 1e-12 * scale)
              << "m=" << m << " d=" << d << " omega=" << omega << " zeta=" << zeta << " h=" << h;
        }
      }
    }
  }
}

// ---- observed order: part of the stiffness moved into f ----

class LinearSpringForce final : public ForceTerm {
 public:
  LinearSpringForce(double kappa, double f0, double big_omega)
      : kappa_(kappa), f0_(f0), w_(big_omega) {}
  std::string Name() const override { return "spring+harmonic"; }
  void AddForce(double t, const Vector& q, const Vector&, Vector& f) const override {
    f[0] += -kappa_ * q[0] + f0_ * std::cos(w_ * t);
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector&, const Vector&, Triplets& dq, Triplets&) const override {
    dq.emplace_back(0, 0, -kappa_);
  }

 private:
  double kappa_, f0_, w_;
};

// z'' + c z' + K z = F cos(W t) in closed form (K = omega^2 + kappa, underdamped).
LD HarmonicExact(LD c, LD K, LD F, LD W, LD z0, LD v0, LD t) {
  // steady state A cos + B sin
  const LD den = (K - W * W) * (K - W * W) + c * c * W * W;
  const LD A = F * (K - W * W) / den, B = F * c * W / den;
  const Impulse g{c, K};
  const LD y0 = z0 - A, y1 = v0 - B * W;
  return A * std::cos(W * t) + B * std::sin(W * t) + y0 * (g.dg(t) + c * g.g(t)) + y1 * g.g(t);
}

double ErrorAt(int m, double h) {
  Vector om(1), ze(1);
  om << 2.0;
  ze << 0.05;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(om, ze);
  sys.AddForceTerm(std::make_shared<LinearSpringForce>(3.0, 1.0, 1.3));
  ExactModalOptions opt;
  opt.degree = m;
  opt.force_rtol = 1e-15;
  opt.force_atol = 1e-15;
  ExactModal ex(opt);
  State s = MakeState(1, 0.0, h);
  s.q[0] = 0.5;
  ex.Initialize(sys, s);
  const int steps = static_cast<int>(std::lround(4.0 / h));
  double err = 0;
  for (int n = 1; n <= steps; ++n) {
    ex.AdvanceTo(s, n);
    err = std::max(err, double(std::fabs(s.q[0] - HarmonicExact(0.2, 7.0, 1.0, 1.3, 0.5, 0.0, s.time()))));
  }
  return err;
}

TEST(ExactModal, ObservedOrderIs1_2_4_6ForDegrees0To3) {
  // orders: m = 0 exponential Euler (1); m >= 1 collocation at m + 1 Lobatto nodes (2m)
  const int expected[4] = {1, 2, 4, 6};
  const double h0[4] = {0.02, 0.04, 0.1, 0.2};
  for (int m = 0; m <= 3; ++m) {
    const double e1 = ErrorAt(m, h0[m]), e2 = ErrorAt(m, h0[m] / 2), e3 = ErrorAt(m, h0[m] / 4);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
    std::printf("m=%d errors %.3e %.3e %.3e  orders %.2f %.2f\n", m, e1, e2, e3, p1, p2);
    // asymptotic rate within 0.3 (the pre-asymptotic term shows in the first pair)
    EXPECT_NEAR(p2, expected[m], 0.3) << "m=" << m;
  }
}

// ---- non-diagonal modal damping against the matrix exponential ----

TEST(ExactModal, NonDiagonalModalDampingMatchesTheMatrixExponential) {
  Vector w2(2);
  w2 << 1.0, 9.0;
  Eigen::Matrix2d cd;
  cd << 0.2, 0.15, 0.15, 0.5;
  SparseMatrix c = cd.sparseView();
  const SecondOrderSystem sys = SecondOrderSystem::Modal(w2, c);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.block<2, 2>(0, 2).setIdentity();
  a(2, 0) = -1.0;
  a(3, 1) = -9.0;
  a.block<2, 2>(2, 2) = -cd;
  Eigen::Vector4d y0(1.0, -0.5, 0.0, 1.0);
  auto error = [&](int m, double h) {
    ExactModalOptions opt;
    opt.degree = m;
    opt.force_rtol = 1e-15;
    ExactModal ex(opt);
    State s = MakeState(2, 0.0, h);
    s.q << y0[0], y0[1];
    s.v << y0[2], y0[3];
    ex.Initialize(sys, s);
    ex.AdvanceTo(s, std::lround(5.0 / h));
    const Eigen::Vector4d y = (a * s.time()).exp() * y0;
    Eigen::Vector4d got(s.q[0], s.q[1], s.v[0], s.v[1]);
    return (got - y).cwiseAbs().maxCoeff();
  };
  // the off-diagonal damping is iterated as a force, so the scheme keeps its order:
  // 2 for m = 1, 4 for m = 2 (within 0.2 of the rate); m = 3 reaches round-off
  const double e1 = error(1, 0.01), e1h = error(1, 0.005);
  EXPECT_NEAR(std::log2(e1 / e1h), 2.0, 0.2) << e1 << " " << e1h;
  const double e2 = error(2, 0.04), e2h = error(2, 0.02);
  EXPECT_NEAR(std::log2(e2 / e2h), 4.0, 0.2) << e2 << " " << e2h;
  // m = 3 at h = 0.01 (omega h = 0.03): order 6 error ~ 1e-14, plus round-off of 500
  // steps ~ 1e-13: 1e-12
  EXPECT_LE(error(3, 0.01), 1e-12);
}

// ---- tiny steps: no round-off drift ----

TEST(ExactModal, TinyStepsStayOnTheClosedFormWithGravity) {
  const SdofProblem p = SeedSdofProblem(false);
  const SecondOrderSystem sys = BuildSdofSystem(p);
  ExactModal ex;
  const double h = 1e-7;
  State s = MakeState(1, 0.0, h);
  ex.Initialize(sys, s);
  const double w = p.omega_rad_s, z = p.damping_ratio, wd = w * std::sqrt(1 - z * z);
  const double xs = p.gravity_N / (w * w);
  double max_err = 0;
  for (int k = 1; k <= 100; ++k) {
    ex.AdvanceTo(s, k * 10000);
    const double t = s.time();
    const double xr =
        xs * (1 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
    max_err = std::max(max_err, std::fabs(s.q[0] - xr));
  }
  // 1e6 steps to x ~ 0.05 m: compensated summation keeps it at a few ulps of x, the
  // closed form here is double (cancellation in 1 - e(...) ~ 1e-16 x_s = 2.5e-15)
  EXPECT_LE(max_err, 2e-14);
}

// ---- failures ----

// the InputError a default ExactModal's Initialize throws on sys with step h ("" if none)
std::string InitializeRefusal(const SecondOrderSystem& sys, double h) {
  ExactModal ex;
  State s = MakeState(sys.size(), 0.0, h);
  try {
    ex.Initialize(sys, s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExactModal, RefusesANonModalSystem) {
  SparseMatrix m(1, 1), c(1, 1), k(1, 1);
  m.insert(0, 0) = 2.0;
  k.insert(0, 0) = 1.0;
  const std::string why = InitializeRefusal(SecondOrderSystem(m, c, k), 0.01);
  EXPECT_NE(why.find("modal system"), std::string::npos) << why;
}

// a step no modal transfer can cross (omega h = 1e60, beyond its 200 halvings) is refused
// when the integrator starts, naming the mode, also without a study's lower cap
TEST(ExactModal, RefusesAStepTooLongForAModeNamingIt) {
  Vector w2(2);
  w2 << 1.0, 1e120;  // omega = 1 and 1e60 rad/s
  SparseMatrix c(2, 2);
  const std::string why = InitializeRefusal(SecondOrderSystem::Modal(w2, c), 1.0);
  EXPECT_NE(why.find("too long for mode 2 of 2"), std::string::npos) << why;
}

TEST(ExactModal, RefusesDegreeOutOfRange) {
  ExactModalOptions opt;
  opt.degree = 4;
  EXPECT_THROW(ExactModal{opt}, InputError);
}

TEST(ExactModal, NonConvergedIterationFailsWithTimeAndResidual) {
  const SdofProblem p = SeedSdofProblem(true);
  const SecondOrderSystem sys = BuildSdofSystem(p);
  ExactModalOptions opt;
  opt.max_iterations = 1;
  ExactModal ex(opt);
  State s = MakeState(1, 0.0, 1e-3);
  s.q[0] = 0.05;  // inside the contact: f changes over the step
  ex.Initialize(sys, s);
  try {
    ex.AdvanceTo(s, 10);
    FAIL() << "no exception";
  } catch (const StepFailure& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("did not converge"), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = 0"), std::string::npos) << msg;
    EXPECT_EQ(s.n, 0);  // the state stays at the last grid point reached
  }
}

// ---- contact onset located inside the step ----

TEST(ExactModal, LocatingTheContactOnsetRemovesTheKinkError) {
  const SdofProblem p = SeedSdofProblem(true);
  const SdofReference ref(p, 1.0);
  auto run = [&](bool locate) {
    const SecondOrderSystem sys = BuildSdofSystem(p);
    ExactModalOptions opt;
    opt.degree = 3;
    opt.locate_events = locate;
    ExactModal ex(opt);
    State s = MakeState(1, 0.0, 1e-3);
    ex.Initialize(sys, s);
    double err = 0;
    for (int n = 1; n <= 1000; ++n) {
      ex.AdvanceTo(s, n);
      err = std::max(err, std::fabs(s.q[0] - ref.x(s.time())));
    }
    return std::make_pair(err, ex.stats().events);
  };
  const auto [err_on, events_on] = run(true);
  const auto [err_off, events_off] = run(false);
  std::printf("located: error %.3e with %lld events; not located: %.3e\n", err_on,
              static_cast<long long>(events_on), err_off);
  EXPECT_EQ(events_on, static_cast<long long>(ref.switch_times().size()));
  EXPECT_EQ(events_off, 0);
  // m = 3 (order 6) at omega_c h = 0.07 in contact: ~1e-10 of the 1e-2 m amplitude
  EXPECT_LE(err_on, 1e-9);
  EXPECT_LT(err_on, err_off / 10);
}


// ---- the one-dof form (ForceTerm::AddForce1) and its fallback ----

// a term that forwards the Vector calls to another and has no one-dof form of its own:
// the system then has none (HasScalarForm false), and the integrator takes the force and
// the switches through the Vector calls
class WithoutScalarForm final : public ForceTerm {
 public:
  explicit WithoutScalarForm(std::shared_ptr<const ForceTerm> term) : term_(std::move(term)) {}
  std::string Name() const override { return term_->Name(); }
  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override {
    term_->AddForce(t, q, v, f);
  }
  int NumSwitches() const override { return term_->NumSwitches(); }
  void Switches(double t, const Vector& q, const Vector& v, double* s) const override {
    term_->Switches(t, q, v, s);
  }

 private:
  std::shared_ptr<const ForceTerm> term_;
};

SecondOrderSystem SdofWithoutScalarForm(const SdofProblem& p) {
  const SecondOrderSystem with = BuildSdofSystem(p);
  Vector omega(1), zeta(1);
  omega << p.omega_rad_s;
  zeta << p.damping_ratio;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(omega, zeta);
  for (const auto& term : with.force_terms())
    sys.AddForceTerm(std::make_shared<WithoutScalarForm>(term));
  return sys;
}

// the seed's §6.1 problem with contact through terms without the one-dof form: on the
// piecewise closed form (as LocatingTheContactOnsetRemovesTheKinkError), and the same bits,
// force evaluations and events as through ConstantForce and GapSpring's own one-dof form,
// for every degree
TEST(ExactModal, OneDofTermsWithoutTheScalarFormGiveTheSameBitsAndTheClosedForm) {
  const SdofProblem p = SeedSdofProblem(true);
  const SdofReference ref(p, 1.0);
  const SecondOrderSystem with = BuildSdofSystem(p);
  const SecondOrderSystem without = SdofWithoutScalarForm(p);
  ASSERT_TRUE(with.HasScalarForm());
  ASSERT_FALSE(without.HasScalarForm());
  for (int degree = 0; degree <= 3; ++degree) {
    ExactModalOptions opt;
    opt.degree = degree;
    ExactModal a(opt), b(opt);
    State sa = MakeState(1, 0.0, 1e-3), sb = MakeState(1, 0.0, 1e-3);
    a.Initialize(with, sa);
    b.Initialize(without, sb);
    double err = 0;
    for (int n = 10; n <= 1000; n += 10) {
      a.AdvanceTo(sa, n);
      b.AdvanceTo(sb, n);
      ASSERT_EQ(sa.q[0], sb.q[0]) << "degree " << degree << " step " << n;
      ASSERT_EQ(sa.v[0], sb.v[0]) << "degree " << degree << " step " << n;
      err = std::max(err, std::fabs(sb.q[0] - ref.x(sb.time())));
    }
    EXPECT_EQ(a.stats().force_evals, b.stats().force_evals) << "degree " << degree;
    EXPECT_EQ(a.stats().events, b.stats().events) << "degree " << degree;
    std::printf("degree %d: error %.3e, %lld events\n", degree, err,
                static_cast<long long>(b.stats().events));
    if (degree == 0) continue;  // explicit, order 1: 6e-2 m off at omega_c h = 0.07
    EXPECT_EQ(b.stats().events, static_cast<long long>(ref.switch_times().size()));
    // order m + 1 at omega_c h = 0.07 in contact: 3.4e-5 (m = 1), 2.7e-9, 6e-14
    const double tol[] = {0, 1e-4, 1e-8, 1e-9};
    EXPECT_LE(err, tol[degree]) << "degree " << degree;
  }
}


// ---- stiff contact: Aitken relaxation and step halving ----

// a unit mass held by a stiff spring K the whole time (gap G far below x), m = 1 (nodes
// 0, 1). the step's discrete equations are linear in the end force P1 = g - K (z1 - G):
//   z1 (1 + K gz1) = z0 + ezz z0 + ezv v0 + (gz0 - gz1) P0 + gz1 (g + K G)
// (modal_transfer.h eq. 2 with a0 = P0, a1 = P1 - P0), and the fixed-point map has the
// slope b = -K gz1 in P1. with K gz1 = 1.5 the plain iteration diverges (|b| > 1); Aitken's
// factor for a linear scalar map is 1 / (1 - b) = 0.4, which lands on the fixed point.
TEST(ExactModal, AitkenConvergesWhereThePlainIterationDivergesAndSolvesTheStep) {
  SdofProblem p = SeedSdofProblem(true);
  p.gap_m = 0.0;
  const double h = 1e-3;
  const ModalTransfer t = ComputeModalTransfer(2 * p.damping_ratio * p.omega_rad_s,
                                               p.omega_rad_s * p.omega_rad_s, h);
  p.stiffness_N_per_m = 1.5 / t.gz[1];
  const SecondOrderSystem sys = BuildSdofSystem(p);
  {
    ExactModalOptions opt;
    opt.aitken_after = 0;
    opt.max_subdivisions = 0;
    ExactModal ex(opt);
    State s = MakeState(1, 0.0, h);
    s.q[0] = (p.gravity_N + p.stiffness_N_per_m * p.gap_m) /
                 (p.stiffness_N_per_m + p.omega_rad_s * p.omega_rad_s) + 3e-7;
    ex.Initialize(sys, s);
    EXPECT_THROW(ex.AdvanceTo(s, 1), StepFailure);
  }
  ExactModalOptions opt;
  opt.max_subdivisions = 0;
  ExactModal ex(opt);
  State s = MakeState(1, 0.0, h);
  ex.Initialize(sys, s);
  const double k = p.stiffness_N_per_m, g = p.gravity_N, G = p.gap_m;
  // from rest 0.3 um above the static position x_e = (g + K G) / (K + w^2) (1.6 um): the
  // spring stays engaged (the motion swings 0.3 um about x_e)
  const double x_e = (g + k * G) / (k + p.omega_rad_s * p.omega_rad_s), x0 = x_e + 3e-7;
  const double p0 = g - k * (x0 - G);
  const double z1 = (x0 + t.ezz * x0 + (t.gz[0] - t.gz[1]) * p0 + t.gz[1] * (g + k * G)) /
                    (1 + k * t.gz[1]);
  s.q[0] = x0;
  ex.Initialize(sys, s);
  ex.AdvanceTo(s, 1);
  // converged to force_rtol 1e-12 of |P| ~ 10 N: the end state to ~1e-12 of the motion
  EXPECT_NEAR(s.q[0], z1, 1e-12 * x0);
  EXPECT_GT(s.q[0], G);
}

// a contact no step can resolve (K = 1e200 N/m per unit mass: the nodal forces reach
// 1e195 N, and Aitken's num / den overflowed to inf / inf = NaN): the step into it must
// fail. it was accepted instead, the NaN iterate reading as "no contact" (the gap
// spring's pen > 0 is false for a NaN), and the mass fell through the contact: x = 1.19 m
// at 0.5 s against a gap of 0.03 m, status "ok"
TEST(ExactModal, AContactTooStiffForAnyPieceFailsInsteadOfPassingThrough) {
  SdofProblem p = SeedSdofProblem(true);
  for (const double k : {1e16, 1e160, 1e200, 1e300}) {
    p.stiffness_N_per_m = k;
    const SecondOrderSystem sys = BuildSdofSystem(p);
    ExactModal ex;
    State s = MakeState(1, 0.0, 1e-4);
    ex.Initialize(sys, s);
    try {
      ex.AdvanceTo(s, 5000);
      ADD_FAILURE() << "K = " << k << ": the run went through, x = " << s.q[0] << " m";
    } catch (const StepFailure& e) {
      EXPECT_LT(s.q[0], p.gap_m) << "K = " << k << ": " << e.what();  // left before the contact
    }
  }
}

// the seed's §6.1 oscillator with a contact 2e4 times stiffer (K = 1e8 N/m per unit mass,
// omega_c = 1e4 rad/s) at h = 1e-3: K h^2 / 6 = 17, so the plain iteration fails in
// contact; halving the steps there (to h / 8, K L^2 / 6 = 0.26, omega_c L = 1.25) saves it. against the
// piecewise closed form: m = 3 (order 6) on pieces of omega_c L = 1.25.
TEST(ExactModal, HalvesStepsAtAStiffImpactAndStaysOnTheClosedForm) {
  SdofProblem p = SeedSdofProblem(true);
  p.stiffness_N_per_m = 1e8;
  const SdofReference ref(p, 0.4);
  const SecondOrderSystem sys = BuildSdofSystem(p);
  ExactModalOptions opt;
  opt.degree = 3;
  {
    // neither halving nor relaxation: the step into the contact fails; the piece before
    // the located onset was committed, and the failure puts the state back at the grid
    // point the step started from
    ExactModalOptions o = opt;
    o.max_subdivisions = 0;
    o.aitken_after = 0;
    ExactModal ex(o);
    State s = MakeState(1, 0.0, 1e-3);
    ex.Initialize(sys, s);
    double q_before = 0.0, v_before = 0.0;
    int64_t n_before = 0;
    try {
      for (int n = 1; n <= 400; ++n) {
        q_before = s.q[0];
        v_before = s.v[0];
        n_before = s.n;
        ex.AdvanceTo(s, n);
      }
      FAIL() << "no exception";
    } catch (const StepFailure& e) {
      EXPECT_EQ(s.n, n_before);
      EXPECT_EQ(s.q[0], q_before) << e.what();
      EXPECT_EQ(s.v[0], v_before);
      EXPECT_LT(s.q[0], p.gap_m);  // the failed step was the one into the contact
    }
  }
  // with halving: the run goes through; its error against the closed form falls with h
  const auto run = [&](double h, int64_t& halvings, int64_t& events) {
    ExactModal ex(opt);
    State s = MakeState(1, 0.0, h);
    ex.Initialize(sys, s);
    double err = 0;
    const int n_end = static_cast<int>(std::lround(0.4 / h));
    for (int n = 1; n <= n_end; ++n) {
      ex.AdvanceTo(s, n);
      err = std::max(err, std::fabs(s.q[0] - ref.x(s.time())));
    }
    halvings = ex.stats().rejected;
    events = ex.stats().events;
    return err;
  };
  double err[3];
  for (int k = 0; k < 3; ++k) {
    int64_t halvings = 0, events = 0;
    const double h = 1e-3 / (1 << (2 * k));
    err[k] = run(h, halvings, events);
    std::printf("stiff impact, h %.3e: %lld halvings, %lld events, error %.3e m\n", h,
                static_cast<long long>(halvings), static_cast<long long>(events), err[k]);
    EXPECT_EQ(events, static_cast<long long>(ref.switch_times().size()));
    if (k == 0) {
      EXPECT_GT(halvings, 0);
    }
  }
  // the contact onsets and ends are located, so the error is that of the pieces in
  // contact: it must fall at least as h (order >= 1) from h to h / 4 to h / 16
  EXPECT_LT(err[1], err[0] / 4);
  EXPECT_LT(err[2], err[1] / 4);
}

}  // namespace
}  // namespace rq
