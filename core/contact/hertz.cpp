#include "core/contact/hertz.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "core/types.h"
#include "core/verify.h"

namespace rq::contact {
namespace {

constexpr double kMaxRatio = 1e10;

[[noreturn]] void RefuseHertz(const std::string& what, double value, const std::string& expected) {
  std::ostringstream os;
  os.precision(17);
  os << "contact: " << what << " = " << value << ", expected " << expected;
  throw InputError(os.str());
}

void CheckElastic(const Elastic& b, const char* which) {
  if (!(std::isfinite(b.young_Pa) && b.young_Pa > 0.0))
    RefuseHertz(std::string(which) + ".young_Pa", b.young_Pa, "a finite value > 0");
  if (!(b.poisson > -1.0 && b.poisson <= 0.5))
    RefuseHertz(std::string(which) + ".poisson", b.poisson, "a value in (-1, 0.5]");
}

// K(e), E(e) and the two differences of eq. (4.39) from the arithmetic-geometric mean
// of 1 and k' (Abramowitz & Stegun 17.6): a_0 = 1, b_0 = k', c_0 = e,
//   K = pi / (2 a_inf),  K - E = K (e^2 / 2 + T),  E - k'^2 K = K (e^2 / 2 - T),
//   T = sum_{n >= 1} 2^{n-1} c_n^2,  c_{n+1} = c_n^2 / (4 a_{n+1}).
// working in k' rather than e keeps the line-contact end (k' -> 0, where K depends on
// 1 - e) and the circle end (e -> 0, where K - E cancels in K(e) - E(e)) at full
// precision; (e^2 / 2 - c_1^2) is formed analytically as (1 - k')(1 + 3 k') / 4.
struct Elliptic {
  double K, E, K_minus_E, E_minus_kp2K;
};

Elliptic EllipticFromKPrime(double kp) {
  const double c1 = 0.5 * (1.0 - kp);
  double a = 0.5 * (1.0 + kp);  // a_1
  double b = std::sqrt(kp);     // b_1
  double cn = c1;               // c_1
  double tail = 0.0;            // sum_{n >= 2} 2^{n-1} c_n^2
  double w = 1.0;
  for (int n = 1; n < 12 && cn > 1e-300; ++n) {
    const double a_next = 0.5 * (a + b);
    const double c_next = cn * cn / (4.0 * a_next);
    b = std::sqrt(a * b);
    a = a_next;
    cn = c_next;
    w *= 2.0;
    tail += w * cn * cn;
    if (cn < 1e-17 * a) break;
  }
  const double K = kPi / (2.0 * a);
  const double half_e2 = 0.5 * (1.0 - kp) * (1.0 + kp);
  const double T = c1 * c1 + tail;
  const double head = 0.25 * (1.0 - kp) * (1.0 + 3.0 * kp);  // e^2 / 2 - c_1^2
  Elliptic r;
  r.K = K;
  r.K_minus_E = K * (half_e2 + T);
  r.E_minus_kp2K = K * (head - tail);
  r.E = K - r.K_minus_E;
  return r;
}

// ratio R(k') = (E / k'^2 - K) / (K - E) of eq. (4.39) and dR / d ln k'.
struct RatioEval {
  double R, dR_dv, K, E;
};

RatioEval EvalRatio(double kp) {
  const Elliptic el = EllipticFromKPrime(kp);
  const double K = el.K, E = el.E, D = el.K_minus_E;
  const double kp2 = kp * kp;
  const double R = el.E_minus_kp2K / (kp2 * D);
  // d/dk of numerator and denominator (dK/dk = E/(k k'^2) - K/k, dE/dk = (E - K)/k),
  // times dk/dv = -k'^2 / k, v = ln k'; the factors of k cancel. only steers Newton.
  const double num = 2.0 * E * K / kp2 - 3.0 * E * E / kp2 - K * K + 2.0 * K * E;
  return {R, -num / (D * D), K, E};
}

}  // namespace

double CombinedModulus(const Elastic& body1, const Elastic& body2) {
  CheckElastic(body1, "body1");
  CheckElastic(body2, "body2");
  return 1.0 / ((1.0 - body1.poisson * body1.poisson) / body1.young_Pa +
                (1.0 - body2.poisson * body2.poisson) / body2.young_Pa);
}

Curvatures WheelOnStraightRail(double wheel_rolling_radius_m,
                               double wheel_lateral_curvature_1_per_m,
                               double rail_lateral_curvature_1_per_m, double min_B_over_A) {
  if (!(std::isfinite(wheel_rolling_radius_m) && wheel_rolling_radius_m > 0.0))
    RefuseHertz("wheel_rolling_radius_m", wheel_rolling_radius_m, "a finite value > 0");
  if (!std::isfinite(wheel_lateral_curvature_1_per_m))
    RefuseHertz("wheel_lateral_curvature_1_per_m", wheel_lateral_curvature_1_per_m, "a finite value");
  if (!std::isfinite(rail_lateral_curvature_1_per_m))
    RefuseHertz("rail_lateral_curvature_1_per_m", rail_lateral_curvature_1_per_m, "a finite value");
  if (!(min_B_over_A > 0.0 && min_B_over_A <= 1.0))
    RefuseHertz("min_B_over_A", min_B_over_A, "a value in (0, 1]");
  Curvatures c;
  c.A_1_per_m = 0.5 / wheel_rolling_radius_m;
  c.B_unfloored_1_per_m = 0.5 * (wheel_lateral_curvature_1_per_m + rail_lateral_curvature_1_per_m);
  const double floor = min_B_over_A * c.A_1_per_m;
  c.B_floored = c.B_unfloored_1_per_m < floor;
  c.B_1_per_m = c.B_floored ? floor : c.B_unfloored_1_per_m;
  return c;
}

EllipseShape SolveEllipseShape(double ratio) {
  if (!(ratio >= 1.0 && ratio <= kMaxRatio))
    RefuseHertz("curvature ratio (larger / smaller of A, B)", ratio, "a value in [1, 1e10]");
  EllipseShape s;
  s.ratio = ratio;
  if (ratio - 1.0 <= 1e-9) {
    // circle expansion: R = 1 + (3/4) e^2 + O(e^4), so k' = 1 - (2/3)(R - 1).
    s.k_prime = 1.0 - (2.0 / 3.0) * (ratio - 1.0);
    const Elliptic el = EllipticFromKPrime(s.k_prime);
    s.K = el.K;
    s.E = el.E;
    return s;
  }
  // f(v) = ln R(e^v) - ln ratio decreases in v = ln k' on [v_lo, 0]; f(0) < 0.
  const double target = std::log(ratio);
  double v_lo = std::log(1e-7), v_hi = 0.0;
  double v = -(2.0 / kPi) * target;  // Brewe & Hamrock start
  if (!(v > v_lo && v < v_hi)) v = 0.5 * (v_lo + v_hi);
  RatioEval r{};
  for (int it = 1; it <= 100; ++it) {
    r = EvalRatio(std::exp(v));
    const double f = std::log(r.R) - target;
    s.iterations = it;
    if (f == 0.0) break;
    if (f > 0.0) v_lo = v; else v_hi = v;
    // within 1e-3 of the circle the analytic slope loses digits to cancellation; its
    // limit there is -3/2 (R = 1 + (3/4) e^2), good enough to steer Newton.
    const double df = ratio - 1.0 < 1e-3 ? -1.5 : r.dR_dv / r.R;
    double v_new = (df < 0.0) ? v - f / df : 0.5 * (v_lo + v_hi);
    if (!(v_new > v_lo && v_new < v_hi)) v_new = 0.5 * (v_lo + v_hi);
    const double step = std::abs(v_new - v);
    v = v_new;
    if (step <= 1e-15 * std::max(1.0, std::abs(v))) break;
  }
  s.k_prime = std::exp(v);
  r = EvalRatio(s.k_prime);
  s.K = r.K;
  s.E = r.E;
  RQ_VERIFY(std::isfinite(s.K) && std::isfinite(s.E), "Hertz ellipse solve, ratio " << ratio);
  return s;
}

namespace {

// the fast path's table: ln(1 / k'), ln K, ln E at kTableIntervals + 1 equal steps of
// u = ln(ratio) over [0, ln 1e10], each from SolveEllipseShape; built once, on first use.
constexpr int kTableIntervals = 2048;

struct ShapeTable {
  double h = 0.0;
  double y[3][kTableIntervals + 1] = {};
  ShapeTable() {
    h = std::log(kMaxRatio) / kTableIntervals;
    for (int i = 0; i <= kTableIntervals; ++i) {
      const double ratio = i == kTableIntervals ? kMaxRatio : std::exp(i * h);
      const EllipseShape s = SolveEllipseShape(ratio);
      y[0][i] = -std::log(s.k_prime);
      y[1][i] = std::log(s.K);
      y[2][i] = std::log(s.E);
    }
  }
};

const ShapeTable& Table() {
  static const ShapeTable table;
  return table;
}

}  // namespace

EllipseShape EllipseShapeFast(double ratio) {
  if (!(ratio >= 1.0 && ratio <= kMaxRatio))
    RefuseHertz("curvature ratio (larger / smaller of A, B)", ratio, "a value in [1, 1e10]");
  const ShapeTable& t = Table();
  const double x = std::log(ratio) / t.h;
  // 4-point Lagrange on nodes i0 .. i0 + 3 around x, shifted inside at the ends.
  int i0 = static_cast<int>(x) - 1;
  i0 = std::clamp(i0, 0, kTableIntervals - 3);
  const double s = x - i0;  // in [0, 3]
  const double w0 = -(s - 1.0) * (s - 2.0) * (s - 3.0) / 6.0;
  const double w1 = s * (s - 2.0) * (s - 3.0) / 2.0;
  const double w2 = -s * (s - 1.0) * (s - 3.0) / 2.0;
  const double w3 = s * (s - 1.0) * (s - 2.0) / 6.0;
  double out[3];
  for (int k = 0; k < 3; ++k) {
    const double* y = t.y[k] + i0;
    out[k] = w0 * y[0] + w1 * y[1] + w2 * y[2] + w3 * y[3];
  }
  EllipseShape e;
  e.ratio = ratio;
  e.k_prime = std::exp(-out[0]);
  e.K = std::exp(out[1]);
  e.E = std::exp(out[2]);
  return e;
}

HertzContact::HertzContact(double A_1_per_m, double B_1_per_m, const Elastic& body1,
                           const Elastic& body2, ShapeSolve solve)
    : A_(A_1_per_m), B_(B_1_per_m) {
  if (!(std::isfinite(A_) && A_ > 0.0))
    RefuseHertz("A_1_per_m (relative curvature along x)", A_, "a finite value > 0");
  if (!(std::isfinite(B_) && B_ > 0.0))
    RefuseHertz("B_1_per_m (relative curvature along y)", B_,
           "a finite value > 0 (floor B for conformal contact, see WheelOnStraightRail)");
  e_star_ = rq::contact::CombinedModulus(body1, body2);
  const double ratio = std::max(A_, B_) / std::min(A_, B_);
  if (!(ratio <= kMaxRatio))
    RefuseHertz("curvature ratio (larger / smaller of A, B)", ratio, "a value in [1, 1e10]");
  shape_ = solve == ShapeSolve::kExact ? SolveEllipseShape(ratio) : EllipseShapeFast(ratio);
  const double sum = A_ + B_;
  const double kp = shape_.k_prime;
  // n^3 = 3 N E k' / (2 pi (A + B) E*)
  minor_per_force_ = std::cbrt(3.0 * shape_.E * kp / (2.0 * kPi * sum * e_star_));
  k_h_ = (2.0 * kPi * e_star_ / (3.0 * kp)) * std::sqrt(shape_.E) /
         (shape_.K * std::sqrt(shape_.K)) / std::sqrt(sum);
}

HertzState HertzContact::AtForce(double normal_force_N) const {
  if (!(std::isfinite(normal_force_N) && normal_force_N >= 0.0))
    RefuseHertz("normal_force_N", normal_force_N, "a finite value >= 0");
  HertzState s;
  s.normal_force_N = normal_force_N;
  if (normal_force_N == 0.0) return s;
  const double n = minor_per_force_ * std::cbrt(normal_force_N);
  const double m = n / shape_.k_prime;
  s.a_m = A_ <= B_ ? m : n;
  s.b_m = A_ <= B_ ? n : m;
  s.approach_m = (A_ + B_) * n * n * shape_.K / shape_.E;
  s.max_pressure_Pa = 3.0 * normal_force_N / (2.0 * kPi * s.a_m * s.b_m);
  return s;
}

double HertzContact::NormalForce(double approach_m) const {
  return approach_m > 0.0 ? k_h_ * approach_m * std::sqrt(approach_m) : 0.0;
}

double HertzContact::Stiffness(double approach_m) const {
  return approach_m > 0.0 ? 1.5 * k_h_ * std::sqrt(approach_m) : 0.0;
}

HertzState HertzContact::AtApproach(double approach_m) const {
  if (!std::isfinite(approach_m)) RefuseHertz("approach_m", approach_m, "a finite value");
  HertzState s = AtForce(NormalForce(approach_m));
  if (approach_m > 0.0) s.approach_m = approach_m;
  return s;
}

}  // namespace rq::contact
