#include "core/contact/kalker.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "core/types.h"
#include "core/verify.h"

namespace rq::contact {
namespace {

constexpr int kNodes = 19;  // x = 0.1 .. 1.9

// Kalker (1990) Table E.3: per row C11 (nu = 0, 0.25, 0.5), C22 (...), C23 (...), C33 (...).
// rows 0..9: a/b = 0.1 .. 1.0; rows 10..18: b/a = 0.9 .. 0.1.
constexpr double kTable[kNodes][4][3] = {
    {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}, {6.42, 8.28, 11.7}},
    {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}, {3.46, 4.27, 5.66}},
    {{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}, {2.49, 2.96, 3.72}},
    {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.720, 0.823, 0.977}, {2.02, 2.32, 2.77}},
    {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}, {1.74, 1.93, 2.22}},
    {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.930, 1.03, 1.18}, {1.56, 1.68, 1.86}},
    {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}, {1.43, 1.50, 1.60}},
    {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}, {1.34, 1.37, 1.42}},
    {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}, {1.27, 1.27, 1.27}},
    {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}},
    {{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}, {1.16, 1.11, 1.06}},
    {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}, {1.10, 1.04, 0.954}},
    {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}, {1.05, 0.965, 0.852}},
    {{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}, {1.01, 0.892, 0.751}},
    {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}, {0.958, 0.819, 0.650}},
    {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}, {0.912, 0.747, 0.549}},
    {{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}, {0.868, 0.674, 0.446}},
    {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}, {0.828, 0.601, 0.341}},
    {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}, {0.795, 0.526, 0.228}},
};

[[noreturn]] void RefuseKalker(const std::string& what, double value, const std::string& expected) {
  std::ostringstream os;
  os.precision(17);
  os << "contact: " << what << " = " << value << ", expected " << expected;
  throw InputError(os.str());
}

// Fritsch-Carlson slope at node i of column (c, n) on the uniform grid (h = 0.1).
double SlopeAt(int c, int n, int i) {
  auto y = [&](int j) { return kTable[j][c][n]; };
  constexpr double h = 0.1;
  if (i == 0 || i == kNodes - 1) {
    // three-point end slope, made shape-preserving (Fritsch & Carlson; Moler's pchip)
    const int s = i == 0 ? 1 : -1;
    const double d0 = s * (y(i + s) - y(i)) / h, d1 = s * (y(i + 2 * s) - y(i + s)) / h;
    double m = 0.5 * (3.0 * d0 - d1);
    if (m * d0 <= 0.0) m = 0.0;
    else if (d0 * d1 <= 0.0 && std::abs(m) > 3.0 * std::abs(d0)) m = 3.0 * d0;
    return m;
  }
  const double dl = (y(i) - y(i - 1)) / h, dr = (y(i + 1) - y(i)) / h;
  if (dl * dr <= 0.0) return 0.0;
  return 2.0 / (1.0 / dl + 1.0 / dr);  // harmonic mean (equal spacing)
}

// all slopes, computed once on first use.
struct SlopeTable {
  double m[kNodes][4][3];
  SlopeTable() {
    for (int i = 0; i < kNodes; ++i)
      for (int c = 0; c < 4; ++c)
        for (int n = 0; n < 3; ++n) m[i][c][n] = SlopeAt(c, n, i);
  }
};

double Slope(int c, int n, int i) {
  static const SlopeTable table;
  return table.m[i][c][n];
}

// C at x in [0.1, 1.9] for column c and nu node n.
double InterpolateX(int c, int n, double x) {
  double t = (x - 0.1) / 0.1;
  // x = 2 - b/a lands a few ulps off a node (2 - 1/10 != 1.9 in binary): snap to it, so
  // that the printed node values come back exactly
  if (std::abs(t - std::round(t)) < 1e-9) t = std::round(t);
  int i = static_cast<int>(t);
  if (i >= kNodes - 1) i = kNodes - 2;
  if (i < 0) i = 0;
  t -= i;
  constexpr double h = 0.1;
  const double y0 = kTable[i][c][n], y1 = kTable[i + 1][c][n];
  const double m0 = Slope(c, n, i) * h, m1 = Slope(c, n, i + 1) * h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 +
         (t3 - t2) * m1;
}

// quadratic Lagrange in nu of 1 / C through nu = 0, 0.25, 0.5.
double InNu(const double c[3], double nu) {
  const double l0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5));
  const double l1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5));
  const double l2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25));
  return 1.0 / (l0 / c[0] + l1 / c[1] + l2 / c[2]);
}

KalkerCoefficients AtX(double x, double nu) {
  KalkerCoefficients k;
  double* out[4] = {&k.c11, &k.c22, &k.c23, &k.c33};
  for (int c = 0; c < 4; ++c) {
    double v[3];
    for (int n = 0; n < 3; ++n) v[n] = InterpolateX(c, n, x);
    *out[c] = InNu(v, nu);
  }
  return k;
}

// Kalker's g -> 0 asymptotes (kalker.h). a_smaller: a/b = g; else b/a = g.
KalkerCoefficients Asymptote(double g, double nu, bool a_smaller) {
  KalkerCoefficients k;
  if (a_smaller) {
    k.c11 = kPi * kPi / (4.0 * (1.0 - nu));
    k.c22 = kPi * kPi / 4.0;
    k.c23 = kPi * std::sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (std::log(16.0 / g) - 5.0));
    k.c33 = kPi * kPi / (16.0 * (1.0 - nu) * g);
  } else {
    const double L = std::log(16.0 / (g * g));
    const double c3 = 3.0 - std::log(4.0);
    k.c11 = 2.0 * kPi / ((L - 2.0 * nu) * g) * (1.0 + c3 / (L - 2.0 * nu));
    const double d = (1.0 - nu) * L + 2.0 * nu;
    k.c22 = 2.0 * kPi / g * (1.0 + (1.0 - nu) * c3 / d) / d;
    k.c23 = 2.0 * kPi / (3.0 * g * std::sqrt(g) * ((1.0 - nu) * L - 2.0 + 4.0 * nu));
    k.c33 = 0.0;  // none: clamped by the caller
  }
  return k;
}

}  // namespace

KalkerCoefficients KalkerCoefficientsAt(double a_over_b, double poisson) {
  if (!(std::isfinite(a_over_b) && a_over_b > 0.0))
    RefuseKalker("a_over_b (contact ellipse semi-axis ratio)", a_over_b, "a finite value > 0");
  if (!(poisson >= 0.0 && poisson <= 0.5))
    RefuseKalker("poisson (combined, for Kalker's table)", poisson, "a value in [0, 0.5]");
  const bool a_smaller = a_over_b <= 1.0;
  const double g = a_smaller ? a_over_b : 1.0 / a_over_b;
  if (g >= 0.1) return AtX(a_smaller ? g : 2.0 - g, poisson);
  // outside: asymptote scaled to the table's edge node
  const KalkerCoefficients edge = AtX(a_smaller ? 0.1 : 1.9, poisson);
  const KalkerCoefficients at = Asymptote(g, poisson, a_smaller);
  const KalkerCoefficients at_edge = Asymptote(0.1, poisson, a_smaller);
  KalkerCoefficients k;
  k.outside_table = true;
  k.c11 = edge.c11 * at.c11 / at_edge.c11;
  k.c22 = edge.c22 * at.c22 / at_edge.c22;
  k.c23 = edge.c23 * at.c23 / at_edge.c23;
  k.c33 = a_smaller ? edge.c33 * at.c33 / at_edge.c33 : edge.c33;
  return k;
}

ShearPair CombinedShear(const Elastic& body1, const Elastic& body2) {
  CombinedModulus(body1, body2);  // validates both bodies
  const double g1 = body1.young_Pa / (2.0 * (1.0 + body1.poisson));
  const double g2 = body2.young_Pa / (2.0 * (1.0 + body2.poisson));
  ShearPair p;
  p.shear_modulus_Pa = 2.0 / (1.0 / g1 + 1.0 / g2);
  p.poisson = 0.5 * p.shear_modulus_Pa * (body1.poisson / g1 + body2.poisson / g2);
  return p;
}

}  // namespace rq::contact
