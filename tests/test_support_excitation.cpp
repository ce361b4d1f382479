// uniform support excitation (effective loads -M iota ug'') and the seed's sine wave:
// an oscillator against its closed form, and a cantilever pier integrated in full by
// Newmark and in modal coordinates by the exact scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "core/excitation/sine_wave.h"
#include "core/force_terms.h"
#include "core/modal/modal_analysis.h"
#include "core/modal/modal_reduction.h"
#include "core/modal/mode_selection.h"
#include "core/structure/assembly.h"
#include "core/structure/sections.h"
#include "core/types.h"
#include "solvers/exact_modal.h"
#include "solvers/newmark.h"

namespace rq {
namespace {


TEST(SineWave, IsTheSeedInputAndZeroOutsideItsWaves) {
  const excitation::SineWave w{5.4, 1.0, 5, 0.0};
  w.Validate();
  EXPECT_DOUBLE_EQ(w.end_s(), 5.0);
  EXPECT_NEAR(w.Acceleration(0.25), 5.4, 1e-12);
  EXPECT_NEAR(w.Acceleration(4.75), -5.4, 1e-12);
  EXPECT_EQ(w.Acceleration(-0.1), 0.0);
  EXPECT_EQ(w.Acceleration(5.1), 0.0);
  const excitation::SineWave bad{5.4, 0.0, 5, 0.0};
  try {
    bad.Validate();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frequency_hz: expected a number > 0, got 0"),
              std::string::npos)
        << e.what();
  }
}

// u'' + 2 zeta w u' + w^2 u = -A sin(W t) from rest, in closed form (Chopra §3.2)
double ForcedFromRest(double w, double zeta, double A, double W, double t) {
  const double F = -A, K = w * w, c = 2 * zeta * w;
  const double den = (K - W * W) * (K - W * W) + c * c * W * W;
  const double a = -F * c * W / den, b = F * (K - W * W) / den;  // u_p = a cos + b sin
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const double y0 = -a, y1 = -b * W;  // homogeneous part from u(0) = u'(0) = 0
  const double e = std::exp(-zeta * w * t);
  return a * std::cos(W * t) + b * std::sin(W * t) +
         e * (y0 * std::cos(wd * t) + (y1 + zeta * w * y0) / wd * std::sin(wd * t));
}

TEST(SupportExcitation, OscillatorUnderTheSeedSineMatchesTheClosedForm) {
  const excitation::SineWave wave{5.4, 1.0, 5, 0.0};
  Vector om(1), ze(1);
  om << 2 * kPi * 1.2;  // near the 1 Hz input, as the car's lower roll is
  ze << 0.05;
  SecondOrderSystem sys = SecondOrderSystem::ModalDiagonal(om, ze);
  sys.AddForceTerm(std::make_shared<SupportExcitation>(
      Vector::Constant(1, -1.0), [wave](double t) { return wave.Acceleration(t); }));
  ExactModalOptions opt;
  opt.degree = 3;
  ExactModal ex(opt);
  State s = MakeState(1, 0.0, 1e-3);
  ex.Initialize(sys, s);
  double err = 0, peak = 0;
  for (int n = 1; n <= 4000; ++n) {  // inside the five waves (the wave ends at 5 s)
    ex.AdvanceTo(s, n);
    const double ref = ForcedFromRest(om[0], ze[0], 5.4, 2 * kPi, s.time());
    err = std::max(err, std::fabs(s.q[0] - ref));
    peak = std::max(peak, std::fabs(ref));
  }
  // m = 3 is order 6 and the forcing is smooth: (omega h)^6 ~ 2e-13 relative, plus the
  // round-off of 4000 steps; 1e-10 of the peak is far above both
  EXPECT_LE(err, 1e-10 * peak) << "peak " << peak;
}

// structural steel as material 1
structure::Material Steel() {
  structure::Material steel;
  steel.id = 1;
  steel.youngs_modulus_Pa = 2.1e11;
  steel.poisson_ratio = 0.3;
  steel.density_kg_per_m3 = 7850;
  return steel;
}

// a 10 m steel pipe column fixed at its base, bending in x-z, 10 beam elements
structure::Model Column() {
  structure::Model m;
  m.materials.push_back(Steel());
  m.sections.push_back(structure::PipeSection(1, 0.8, 0.02));
  for (int i = 0; i <= 10; ++i) {
    m.AddNode(i, 0.0, 0.0, 1.0 * i);
    m.Fix(i, {structure::kUy, structure::kRx, structure::kRz});
  }
  m.FixAll(0);
  for (int e = 0; e < 10; ++e) m.beams.push_back({e, e, e + 1, 1, 1, Eigen::Vector3d(1, 0, 0)});
  return m;
}

TEST(SupportExcitation, ColumnInAllModesByTheExactSchemeMatchesTheFullModelByNewmark) {
  const structure::AssembledStructure s = structure::Assemble(Column());
  const int n = s.size();
  const Vector iota_x = s.TranslationInfluence().col(0);  // rigid translation along x
  const excitation::SineWave wave{5.4, 1.0, 5, 0.0};
  auto ug = [wave](double t) { return wave.Acceleration(t); };
  const int tip = s.Equation(10, structure::kUx);

  modal::ModalOptions mo;
  mo.n_modes = n;
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, mo);
  const double w1 = std::sqrt(modes.omega_squared[0]), w2 = std::sqrt(modes.omega_squared[1]);
  const auto rayleigh = modal::RayleighFromTwoFrequencies(w1, w2, 0.05);

  // full model: M u'' + (a M + b K) u' + K u = -M iota ug''
  SparseMatrix c = rayleigh.mass_per_s * s.mass + rayleigh.stiffness_s * s.stiffness;
  SecondOrderSystem full(s.mass, c, s.stiffness);
  full.AddForceTerm(std::make_shared<SupportExcitation>(-(s.mass * iota_x), ug));
  NewmarkOptions no;
  no.form = NewmarkForm::kAcceleration;
  Newmark nm(no);
  const double h_full = 1e-4;
  State sf = MakeState(n, 0.0, h_full);
  nm.Initialize(full, sf);

  // every mode kept: the modal model is the full model in other coordinates
  auto reduced_tip = [&](int kept, double h, std::vector<double>& out) {
    modal::Modes m = modes;
    m.omega_squared.conservativeResize(kept);
    m.shapes.conservativeResize(Eigen::NoChange, kept);
    SecondOrderSystem red = modal::ReduceWithRayleigh(m, rayleigh);
    red.AddForceTerm(std::make_shared<SupportExcitation>(-(m.shapes.transpose() * (s.mass * iota_x)), ug));
    ExactModalOptions eo;
    eo.degree = 3;
    ExactModal ex(eo);
    State sr = MakeState(kept, 0.0, h);
    ex.Initialize(red, sr);
    const int stride = static_cast<int>(std::lround(1e-2 / h));
    for (int k = 1; k <= 300; ++k) {
      ex.AdvanceTo(sr, static_cast<int64_t>(k) * stride);
      out.push_back((m.shapes.row(tip) * sr.q)(0));
    }
  };
  std::vector<double> all, three;
  reduced_tip(n, 1e-4, all);
  reduced_tip(3, 1e-4, three);

  double diff_all = 0, diff_three = 0, peak = 0;
  const int stride = static_cast<int>(std::lround(1e-2 / h_full));
  for (int k = 1; k <= 300; ++k) {  // 3 s
    nm.AdvanceTo(sf, static_cast<int64_t>(k) * stride);
    const double u = sf.q[tip];
    peak = std::max(peak, std::fabs(u));
    diff_all = std::max(diff_all, std::fabs(all[k - 1] - u));
    diff_three = std::max(diff_three, std::fabs(three[k - 1] - u));
  }
  std::printf("column: f1 = %.3f Hz, peak tip drift %.4e m; all %d modes vs full: %.3e, "
              "3 modes vs full: %.3e\n",
              w1 / (2 * kPi), peak, n, diff_all, diff_three);
  // the tip drift is the 1 Hz forced part plus the first mode's transient (f1 = 8 Hz,
  // 5 % damping: it decays by e per 0.4 s). Newmark (order 2) at h = 1e-4 errs in phase
  // by (omega h)^2 / 12 per radian: 2.1e-6 on mode 1, over the ~50 rad the transient
  // lives ~1e-4 of its amplitude, and 3e-8 on the forced part; the exact scheme's own
  // error is below 1e-10. 1e-4 of the peak bounds the difference.
  EXPECT_LE(diff_all, 1e-4 * peak);
  EXPECT_GT(peak, 0.0);
}

}  // namespace
}  // namespace rq

namespace rq {
namespace {

// a simply supported steel beam along x, bending in x-z (uz, ry free), n_el elements
structure::Model SimplySupported(int n_el, double length) {
  structure::Model m;
  m.materials.push_back(Steel());
  m.sections.push_back(structure::RectangleSection(1, 0.3, 0.6));
  for (int i = 0; i <= n_el; ++i) {
    m.AddNode(i, length * i / n_el, 0.0, 0.0);
    m.Fix(i, {structure::kUy, structure::kRx, structure::kRz});
  }
  m.Fix(0, {structure::kUx, structure::kUz});
  m.Fix(n_el, {structure::kUz});
  for (int e = 0; e < n_el; ++e) m.beams.push_back({e, e, e + 1, 1, 1, Eigen::Vector3d(0, 1, 0)});
  return m;
}

TEST(StaticCheck, ReducedMidspanDeflectionOfASimplySupportedBeamFollowsTheModalSeries) {
  const double length = 8.0;  // one span of the seed's viaduct
  const structure::AssembledStructure s = structure::Assemble(SimplySupported(20, length));
  Vector load = Vector::Zero(s.size());
  const int mid = s.Equation(10, structure::kUz);
  load[mid] = -1e5;  // 100 kN, a wheel-load scale
  const double ei = 2.1e11 * 0.3 * std::pow(0.6, 3) / 12.0;
  const double exact = -1e5 * std::pow(length, 3) / (48 * ei);  // P L^3 / 48 EI
  modal::ModalOptions mo;
  mo.n_modes = 1;
  const modal::Modes first = modal::SolveModes(s.stiffness, s.mass, mo);
  const modal::StaticCheck one = modal::CheckStaticDeflection(s.stiffness, first, load);
  // the full model is exact at the nodes for a point load (cubic Hermite beams)
  EXPECT_NEAR(one.full[mid], exact, 1e-9 * std::fabs(exact));
  // mode 1 alone carries 96 / pi^4 of the midspan deflection (series of 1/n^4 over odd
  // n: sin(n pi/2)^2 2/(m L) / omega_n^2); FE frequencies are good to ~1e-5 here
  EXPECT_NEAR(one.reduced[mid] / exact, 96.0 / std::pow(kPi, 4), 1e-4);
  EXPECT_NEAR(one.relative_error_at_peak, 1 - 96.0 / std::pow(kPi, 4), 1e-4);
  // the bending modes below 2 kHz (odd ones load the midspan): the error falls to the
  // tail of the series, sum over odd n >= 7 of 96/(pi^4 n^4) < 1e-3
  mo.n_modes = 4;
  const modal::Modes below = modal::SolveModesBelow(s.stiffness, s.mass, 2000.0, mo);
  ASSERT_GE(below.size(), 5);
  EXPECT_LE(below.frequency_hz()[below.size() - 1], 2000.0);
  const modal::StaticCheck many = modal::CheckStaticDeflection(s.stiffness, below, load);
  std::printf("static check, 100 kN at midspan of an 8 m beam: 1 mode %.3e, %d modes below "
              "2 kHz %.3e relative error\n",
              one.relative_error_at_peak, below.size(), many.relative_error_at_peak);
  EXPECT_LT(many.relative_error_at_peak, 1e-3);
  EXPECT_LT(many.relative_error_at_peak, one.relative_error_at_peak / 10);
}

TEST(StaticCheck, RefusesABadFrequencyLimit) {
  const structure::AssembledStructure s = structure::Assemble(SimplySupported(4, 8.0));
  modal::ModalOptions mo;
  EXPECT_THROW(modal::SolveModesBelow(s.stiffness, s.mass, -1.0, mo), InputError);
}

}  // namespace
}  // namespace rq
