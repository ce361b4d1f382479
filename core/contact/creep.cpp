#include "core/contact/creep.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "core/contact/fastsim.h"
#include "core/contact/kalker.h"
#include "core/verify.h"

namespace rq::contact {
namespace {

[[noreturn]] void Refuse(const std::string& what, double value, const std::string& expected) {
  std::ostringstream os;
  os.precision(17);
  os << "creep input: " << what << " = " << value << ", expected " << expected;
  throw InputError(os.str());
}

}  // namespace

void CheckCreepInput(const CreepInput& in) {
  if (!std::isfinite(in.xi_x)) Refuse("xi_x", in.xi_x, "a finite value");
  if (!std::isfinite(in.xi_y)) Refuse("xi_y", in.xi_y, "a finite value");
  if (!std::isfinite(in.phi_1_per_m)) Refuse("phi_1_per_m", in.phi_1_per_m, "a finite value");
  if (!(std::isfinite(in.a_m) && in.a_m > 0.0)) Refuse("a_m", in.a_m, "a finite value > 0");
  if (!(std::isfinite(in.b_m) && in.b_m > 0.0)) Refuse("b_m", in.b_m, "a finite value > 0");
  if (!(std::isfinite(in.normal_force_N) && in.normal_force_N >= 0.0))
    Refuse("normal_force_N", in.normal_force_N, "a finite value >= 0");
  if (!(std::isfinite(in.friction) && in.friction >= 0.0))
    Refuse("friction", in.friction, "a finite value >= 0");
  if (!(std::isfinite(in.shear_modulus_Pa) && in.shear_modulus_Pa > 0.0))
    Refuse("shear_modulus_Pa", in.shear_modulus_Pa, "a finite value > 0");
  if (!(in.poisson >= 0.0 && in.poisson <= 0.5))
    Refuse("poisson", in.poisson, "a value in [0, 0.5]");
}

CreepResult LinearCreep(const CreepInput& in) {
  CheckCreepInput(in);
  CreepResult r;
  const KalkerCoefficients k = KalkerCoefficientsAt(in.a_m / in.b_m, in.poisson);
  r.outside_table = k.outside_table;
  if (in.normal_force_N == 0.0) return r;  // wheel lifted: no creep force (seed §3.1)
  const double G = in.shear_modulus_Pa;
  const double c2 = in.a_m * in.b_m, c = std::sqrt(c2);
  r.fx_N = -G * c2 * k.c11 * in.xi_x;
  r.fy_N = -G * c2 * k.c22 * in.xi_y - G * c2 * c * k.c23 * in.phi_1_per_m;
  r.mz_Nm = G * c2 * c * k.c23 * in.xi_y - G * c2 * c2 * k.c33 * in.phi_1_per_m;
  return r;
}

double ShenHedrickElkinsFactor(double beta) {
  if (!(beta >= 0.0)) Refuse("beta (|F| / (mu N))", beta, "a value >= 0");
  if (beta <= 3.0) return 1.0 - beta / 3.0 + beta * beta / 27.0;
  return 1.0 / beta;
}

namespace {

// linear theory, then Fx, Fy and Mz scaled by factor(|F| / mu N) (1 at beta -> 0); no
// force at all where mu N is 0.
CreepResult Saturate(const CreepInput& in, double (*factor)(double)) {
  CreepResult r = LinearCreep(in);
  const double f = std::hypot(r.fx_N, r.fy_N);
  if (f == 0.0) return r;
  const double limit = in.friction * in.normal_force_N;
  const double k = limit > 0.0 ? factor(f / limit) : 0.0;
  r.fx_N *= k;
  r.fy_N *= k;
  r.mz_Nm *= k;
  r.saturation = k;
  return r;
}

}  // namespace

CreepResult ShenHedrickElkinsCreep(const CreepInput& in) {
  return Saturate(in, ShenHedrickElkinsFactor);
}

double PolachFactor(double beta) {
  if (!(beta >= 0.0)) Refuse("beta (|F| / (mu N))", beta, "a value >= 0");
  const double e = 0.25 * std::numbers::pi * beta;
  if (e < 1e-4) return 1.0 - (2.0 / 3.0) * e * e;  // series: (2/pi)(2e - 4e^3/3) / (4e/pi)
  return (2.0 / std::numbers::pi) * (e / (1.0 + e * e) + std::atan(e)) / beta;
}

CreepResult PolachCreep(const CreepInput& in) { return Saturate(in, PolachFactor); }

CreepResult CreepForces(const CreepInput& in, CreepModel model, const FastsimOptions& options) {
  switch (model) {
    case CreepModel::kLinear:
      return LinearCreep(in);
    case CreepModel::kShenHedrickElkins:
      return ShenHedrickElkinsCreep(in);
    case CreepModel::kPolach:
      return PolachCreep(in);
    case CreepModel::kFastsim:
      return Fastsim(in, options);
  }
  RQ_VERIFY(false, "unknown CreepModel " << static_cast<int>(model));
}

}  // namespace rq::contact
