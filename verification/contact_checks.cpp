#include "verification/contact_checks.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/types.h"
#include "core/contact/creep.h"
#include "core/contact/fastsim.h"
#include "core/contact/hertz.h"
#include "core/contact/kalker.h"

namespace rq::verification {
namespace {

namespace ct = rq::contact;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Check MakeContactCheck(const std::string& group, const std::string& name, const std::string& ref,
           double computed, double expected, double limit, const std::string& unit,
           bool absolute = false) {
  return Check{group, name, ref, computed, expected, limit, absolute, unit};
}


// the strip solution of the simplified theory for pure longitudinal creep, Hertzian
// bound (tests/test_creep.cpp StripSolution explains it): closed form per strip, eta by
// a 100 000-point midpoint rule (~1e-7).
double StripSolutionHertzian(const ct::CreepInput& in) {
  const double k = in.xi_x / ct::FastsimFlexibilities(in).L1;
  const double a = in.a_m, b = in.b_m;
  const double p0 = 3.0 * in.normal_force_N / (2.0 * kPi * a * b);
  const int n = 100000;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const double eta = -1.0 + (i + 0.5) * 2.0 / n;
    const double l = a * std::sqrt(1.0 - eta * eta);
    const double g0 = in.friction * p0 * std::sqrt(1.0 - eta * eta);
    const double r = k * l / g0;
    const double xc = (r * r - 1.0) / (r * r + 1.0);
    const double slip = g0 * l * (0.5 * (xc * std::sqrt(1.0 - xc * xc) + std::asin(xc)) + kPi / 4.0);
    total += (k * l * l * (1.0 - xc) * (1.0 - xc) / 2.0 + slip) * (2.0 / n);
  }
  return -total * b;
}

}  // namespace

Checks HertzChecks() {
  Checks out;
  const std::string g = "hertz";
  const double e_star = ct::CombinedModulus({}, {});
  {
    // sphere R = 0.05 m, 10 kN: a = (3 N R / (4 E*))^{1/3}; rounding only (16 eps)
    const double R = 0.05, N = 1e4;
    const ct::HertzState s = ct::HertzContact(0.5 / R, 0.5 / R).AtForce(N);
    const double a = std::cbrt(3.0 * N * R / (4.0 * e_star));
    out.push_back(MakeContactCheck(g, "sphere R 0.05 m, 10 kN: contact radius", "Hertz closed form",
                       s.a_m * 1e3, a * 1e3, 16 * kEps, "mm"));
    out.push_back(MakeContactCheck(g, "sphere R 0.05 m, 10 kN: approach", "Hertz closed form a^2/R",
                       s.approach_m * 1e3, a * a / R * 1e3, 16 * kEps, "mm"));
  }
  {
    // wheel r 0.46 m on rail crown 0.3 m, 100 kN; converged trapezoid: 1e-12
    const ct::Curvatures c = ct::WheelOnStraightRail(0.46, 0.0, 1.0 / 0.3);
    const ct::HertzContact h(c);
    const ct::HertzState s = h.AtForce(1e5);
    const HertzQuadrature q = HertzIntegrals(s.a_m, s.b_m, s.max_pressure_Pa, e_star);
    const double d = q.delta, A = q.A, B = q.B;
    const std::string ref = "trapezoid quadrature of the Hertz potential (4000 panels)";
    out.push_back(MakeContactCheck(g, "wheel 0.46 / crown 0.3 m, 100 kN: A from a, b, p0", ref, A,
                       c.A_1_per_m, 1e-12, "1/m"));
    out.push_back(MakeContactCheck(g, "wheel 0.46 / crown 0.3 m, 100 kN: B from a, b, p0", ref, B,
                       c.B_1_per_m, 1e-12, "1/m"));
    out.push_back(MakeContactCheck(g, "wheel 0.46 / crown 0.3 m, 100 kN: approach", ref, s.approach_m * 1e3,
                       d * 1e3, 1e-12, "mm"));
    out.push_back(MakeContactCheck(g, "wheel 0.46 / crown 0.3 m: N(delta(100 kN))", "identity",
                       h.NormalForce(s.approach_m) * 1e-3, 100.0, 8 * kEps, "kN"));
    const ct::HertzContact fast(c, {}, {}, ct::ShapeSolve::kTable);
    out.push_back(MakeContactCheck(g, "wheel 0.46 / crown 0.3 m: K_H, table fast path", "exact solve",
                       fast.K_H(), h.K_H(), 3e-10, "N/m^1.5"));
  }
  {
    // B/A = 1e6: the central strip as a cylinder, b_line / b = (A + B) / (B E(e)) -> 1;
    // at this ratio k' = 3.5e-4 and 1 - E(e) ~ k'^2 ln(4/k') / 2 ~ 6e-7: limit 1e-5
    const ct::HertzState s = ct::HertzContact(1.0, 1e6).AtForce(1e4);
    const double q = 0.5 * kPi * s.max_pressure_Pa * s.b_m;
    const double b_line = std::sqrt(4.0 * q / (2.0 * 1e6 * kPi * e_star));
    out.push_back(MakeContactCheck(g, "B/A = 1e6: half-width vs the line contact of the central strip",
                       "Hertz line contact (Johnson §4.3)", s.b_m * 1e3, b_line * 1e3, 1e-5,
                       "mm"));
  }
  return out;
}

Checks CreepChecks() {
  Checks out;
  const std::string g = "creep";
  {
    // Kalker (1990) Table E.3 as printed, at nodes (interpolants pass through nodes;
    // 1 / (1 / C) round trip: 4 eps)
    const ct::KalkerCoefficients k = ct::KalkerCoefficientsAt(1.0, 0.25);
    const std::string ref = "Kalker (1990) Table E.3, a/b = 1, nu = 0.25";
    out.push_back(MakeContactCheck(g, "C11 at a/b = 1, nu = 0.25", ref, k.c11, 4.12, 4 * kEps, "-"));
    out.push_back(MakeContactCheck(g, "C22 at a/b = 1, nu = 0.25", ref, k.c22, 3.67, 4 * kEps, "-"));
    out.push_back(MakeContactCheck(g, "C23 at a/b = 1, nu = 0.25", ref, k.c23, 1.47, 4 * kEps, "-"));
    out.push_back(MakeContactCheck(g, "C33 at a/b = 1, nu = 0.25", ref, k.c33, 1.19, 4 * kEps, "-"));
    const ct::KalkerCoefficients k2 = ct::KalkerCoefficientsAt(1.0 / 0.3, 0.5);
    out.push_back(MakeContactCheck(g, "C22 at b/a = 0.3, nu = 0.5", "Kalker (1990) Table E.3", k2.c22,
                       7.51, 4 * kEps, "-"));
  }
  // a wheel r = 0.43 m on a 0.3 m crown under 70 kN, mu = 0.3, steel
  const ct::HertzState hs =
      ct::HertzContact(ct::WheelOnStraightRail(0.43, 0.0, 1.0 / 0.3)).AtForce(7e4);
  ct::CreepInput in;
  in.a_m = hs.a_m;
  in.b_m = hs.b_m;
  in.normal_force_N = 7e4;
  in.friction = 0.3;
  const double mu_n = in.friction * in.normal_force_N;
  {
    // Shen-Hedrick-Elkins: beta = 100 gives |F| = mu N (the brief: within 1e-3); beta =
    // 1e-6: eps = 1 - beta/3 + ..., so the ratio to linear is within 1e-6 of 1
    ct::CreepInput unit = in;
    unit.xi_x = 1.0;
    const double per_unit = -ct::LinearCreep(unit).fx_N;  // |Fx| per unit xi_x
    ct::CreepInput big = in;
    big.xi_x = 100.0 * mu_n / per_unit;
    out.push_back(MakeContactCheck(g, "Shen-Hedrick-Elkins at beta = 100: |Fx| / (mu N)", "saturation limit",
                       -ct::ShenHedrickElkinsCreep(big).fx_N / mu_n, 1.0, 1e-3, "-"));
    out.push_back(MakeContactCheck(g, "Polach at beta = 100: |Fx| / (mu N)", "saturation limit",
                       -ct::PolachCreep(big).fx_N / mu_n, 1.0, 1e-3, "-"));
    ct::CreepInput small = in;
    small.xi_x = 1e-6 * mu_n / per_unit;
    out.push_back(MakeContactCheck(g, "Shen-Hedrick-Elkins at beta = 1e-6: F / F_linear", "linear theory",
                       ct::ShenHedrickElkinsCreep(small).fx_N / ct::LinearCreep(small).fx_N,
                       1.0, 1e-6, "-"));
    out.push_back(MakeContactCheck(g, "Shen-Hedrick-Elkins factor at beta = 3 (polynomial branch)",
                       "1 / beta branch at 3", ct::ShenHedrickElkinsFactor(3.0), 1.0 / 3.0,
                       4 * kEps, "-"));
  }
  {
    // FASTSIM, small creepage: the grid sums give exactly (1 + 1/(2 ny^2)) times the
    // linear theory (fastsim.h); the rest is rounding (~1e-13)
    ct::CreepInput s = in;
    s.xi_x = 1e-7;
    const ct::FastsimOptions o;
    const double expected = 1.0 + 1.0 / (2.0 * o.n_strips * o.n_strips);
    out.push_back(MakeContactCheck(g, "FASTSIM xi_x = 1e-7: Fx / Fx_linear", "simplified theory (L1 from C11)",
                       ct::Fastsim(s, o).fx_N / ct::LinearCreep(s).fx_N, expected, 1e-12, "-"));
    s.xi_x = 0.0;
    s.xi_y = 1e-7;
    out.push_back(MakeContactCheck(g, "FASTSIM xi_y = 1e-7: Fy / Fy_linear", "simplified theory (L2 from C22)",
                       ct::Fastsim(s, o).fy_N / ct::LinearCreep(s).fy_N, expected, 1e-12, "-"));
    // full slip: |Fx| = mu N exactly on any grid (the bound is normalised to N)
    ct::CreepInput f = in;
    f.xi_x = 1.0;
    out.push_back(MakeContactCheck(g, "FASTSIM xi_x = 1 (full slip): -Fx / (mu N)", "Coulomb limit",
                       -ct::Fastsim(f, o).fx_N / mu_n, 1.0, 1e-12, "-"));
    // pure spin: Fy has the sign of -phi (Kalker: Fy = -G c^3 C23 phi)
    ct::CreepInput sp = in;
    sp.phi_1_per_m = 1.0;
    out.push_back(MakeContactCheck(g, "FASTSIM pure spin phi = +1 /m: -Fy / (mu N) > 0", "Kalker's sign",
                       -ct::Fastsim(sp, o).fy_N / mu_n, 0.0, 1e-6, "-", false));
    out.back().at_least = true;
    // beta_lin = 1: Polach's closed form is the strip solution (1e-6 covers the
    // quadrature); FASTSIM converges to it at first order or better (error ratio >= 4
    // from 40 x 40 to 160 x 160)
    {
      ct::CreepInput m = in;
      m.xi_x = 1.0;
      m.xi_x = mu_n / (-ct::LinearCreep(m).fx_N);
      const double strip = StripSolutionHertzian(m);
      out.push_back(MakeContactCheck(g, "Polach at beta_lin = 1 vs the simplified theory's strip solution",
                         "strip integral, Hertzian bound", ct::PolachCreep(m).fx_N / strip, 1.0,
                         1e-6, "-"));
      ct::FastsimOptions o40, o160;
      o160.n_strips = o160.n_elements = 160;
      const double e40 = std::abs(ct::Fastsim(m, o40).fx_N / strip - 1.0);
      const double e160 = std::abs(ct::Fastsim(m, o160).fx_N / strip - 1.0);
      Check c = MakeContactCheck(g, "FASTSIM error 40x40 / 160x160 at beta_lin = 1 (>= 4: order >= 1)",
                     "strip integral, Hertzian bound", e40 / e160, 0.0, 4.0, "-");
      c.at_least = true;
      out.push_back(c);
    }
    // reported: FASTSIM vs Shen-Hedrick-Elkins where the linear force equals mu N
    ct::CreepInput m = in;
    m.xi_x = 1.0;
    m.xi_x = mu_n / (-ct::LinearCreep(m).fx_N);
    const double she = ct::ShenHedrickElkinsCreep(m).fx_N, fs = ct::Fastsim(m, o).fx_N;
    Check d = MakeContactCheck(g, "reported: |FASTSIM / Shen-Hedrick-Elkins - 1| at beta_linear = 1",
                   "no assertion (the two theories differ)", std::abs(fs / she - 1.0), 0.0, 0.0,
                   "-");
    d.at_least = true;
    out.push_back(d);
  }
  return out;
}

HertzQuadrature HertzIntegrals(double a, double b, double p0, double e_star) {
  const double s = std::sqrt(a * b);
  const int n = 4000;
  const double h = 0.5 * kPi / n;
  double i0 = 0.0, ia = 0.0, ib = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * h;
    const double c2 = std::cos(t) * std::cos(t), s2 = std::sin(t) * std::sin(t);
    const double pa = a * a * c2 + s * s * s2, pb = b * b * c2 + s * s * s2;
    const double g = 2.0 * s / std::sqrt(pa * pb);
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    i0 += w * g;
    ia += w * g * c2 / pa;
    ib += w * g * c2 / pb;
  }
  const double c = p0 * a * b / (2.0 * e_star) * h;
  return {c * i0, c * ia, c * ib};
}

Checks ContactChecks() {
  Checks out = HertzChecks();
  const Checks creep = CreepChecks();
  out.insert(out.end(), creep.begin(), creep.end());
  return out;
}

}  // namespace rq::verification
