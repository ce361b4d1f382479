#include "core/contact/fastsim.h"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "core/contact/kalker.h"
#include "core/types.h"
#include "core/verify.h"

namespace rq::contact {
namespace {


Flexibilities FlexibilitiesFrom(const CreepInput& in, const KalkerCoefficients& k) {
  const double a = in.a_m, G = in.shear_modulus_Pa, c = std::sqrt(in.a_m * in.b_m);
  return {8.0 * a / (3.0 * k.c11 * G), 8.0 * a / (3.0 * k.c22 * G),
          kPi * a * a / (4.0 * G * c * k.c23)};
}

}  // namespace

Flexibilities FastsimFlexibilities(const CreepInput& in) {
  CheckCreepInput(in);
  return FlexibilitiesFrom(in, KalkerCoefficientsAt(in.a_m / in.b_m, in.poisson));
}

CreepResult Fastsim(const CreepInput& in, const FastsimOptions& options) {
  CheckCreepInput(in);
  if (options.n_strips < 2 || options.n_elements < 2 || options.n_elements > kMaxElements) {
    std::ostringstream os;
    os << "fastsim options: n_strips = " << options.n_strips
       << ", n_elements = " << options.n_elements << ", expected n_strips >= 2 and "
       << "n_elements in [2, " << kMaxElements << "]";
    throw InputError(os.str());
  }
  const KalkerCoefficients k = KalkerCoefficientsAt(in.a_m / in.b_m, in.poisson);
  CreepResult r;
  r.outside_table = k.outside_table;
  if (in.normal_force_N == 0.0) return r;
  const Flexibilities f = FlexibilitiesFrom(in, k);
  const double a = in.a_m, b = in.b_m;
  const int ny = options.n_strips, nx = options.n_elements;
  const double dy = 2.0 * b / ny;
  const bool hertzian = options.bound == TractionBound::kHertzian;
  auto shape1 = [hertzian](double t) {  // the 1D factor of the pressure shape
    const double q = 1.0 - t * t;
    return q <= 0.0 ? 0.0 : (hertzian ? std::sqrt(q) : q);
  };
  // the shape separates on the grid: at y = b eta, x = a(y) xi, 1 - x^2/a^2 - y^2/b^2 =
  // (1 - eta^2)(1 - xi^2), and every strip has its centres at the same xi_j. the xi
  // factors go to a fixed stack buffer (no allocation).
  std::array<double, kMaxElements> sx_j;
  double sum_x = 0.0;
  for (int j = 0; j < nx; ++j) {
    sx_j[j] = shape1(1.0 - (j + 0.5) * 2.0 / nx);
    sum_x += sx_j[j];
  }
  // pass 1: the discrete integral of the pressure shape over the element centres
  double shape_sum = 0.0;
  for (int i = 0; i < ny; ++i) {
    const double eta = -1.0 + (i + 0.5) * 2.0 / ny;
    const double dx = 2.0 * a * std::sqrt(1.0 - eta * eta) / nx;
    shape_sum += shape1(eta) * sum_x * dx * dy;
  }
  RQ_VERIFY(shape_sum > 0.0, "FASTSIM pressure sum " << shape_sum);
  const double bound_scale = in.friction * in.normal_force_N / shape_sum;

  // pass 2: march each strip from its leading edge
  const double sx = in.xi_x / f.L1, sy = in.xi_y / f.L2, sphi = in.phi_1_per_m / f.L3;
  double fx = 0.0, fy = 0.0, mz = 0.0, slip_area = 0.0, area = 0.0;
  for (int i = 0; i < ny; ++i) {
    const double eta = -1.0 + (i + 0.5) * 2.0 / ny;
    const double y = b * eta;
    const double ay = a * std::sqrt(1.0 - eta * eta);
    const double dx = 2.0 * ay / nx;
    const double strip_bound = bound_scale * shape1(eta);
    const double wx = sx - sphi * y;  // w_x / L, constant along the strip
    double px = 0.0, py = 0.0, x_prev = ay;
    double fx_s = 0.0, fy_s = 0.0, mz_s = 0.0;
    int n_slip = 0;
    for (int j = 0; j < nx; ++j) {
      const double x = ay - (j + 0.5) * dx;
      const double step = x_prev - x;
      px -= wx * step;
      py -= (sy + sphi * 0.5 * (x_prev + x)) * step;
      x_prev = x;
      const double g = strip_bound * sx_j[j];
      const double p2 = px * px + py * py;  // tractions ~1e9 Pa: no overflow
      if (p2 > g * g) {
        const double s = g / std::sqrt(p2);
        px *= s;
        py *= s;
        ++n_slip;
      }
      fx_s += px;
      fy_s += py;
      mz_s += x * py - y * px;
    }
    const double da = dx * dy;
    fx += fx_s * da;
    fy += fy_s * da;
    mz += mz_s * da;
    slip_area += n_slip * da;
    area += nx * da;
  }
  r.fx_N = fx;
  r.fy_N = fy;
  r.mz_Nm = mz;
  r.slip_area_fraction = slip_area / area;
  const double G = in.shear_modulus_Pa, c2 = a * b, c = std::sqrt(c2);
  const double lin = std::hypot(G * c2 * k.c11 * in.xi_x,
                                G * c2 * k.c22 * in.xi_y + G * c2 * c * k.c23 * in.phi_1_per_m);
  r.saturation = lin > 0.0 ? std::hypot(fx, fy) / lin : 1.0;
  return r;
}

}  // namespace rq::contact
