#include "core/modal/modal_reduction.h"

#include <sstream>

#include "core/verify.h"

namespace rq::modal {
namespace {

// omega^2 with the round-off of rigid-body modes (|omega^2| below 1e-8 of the largest)
// set to 0; a clearly negative one is a user's shift problem.
Vector CleanOmegaSquared(const Modes& modes) {
  Vector w2 = modes.omega_squared;
  const double scale = w2.cwiseAbs().maxCoeff();
  for (int i = 0; i < w2.size(); ++i) {
    if (w2[i] >= 0.0) continue;
    if (-w2[i] <= 1e-8 * scale) {
      w2[i] = 0.0;
      continue;
    }
    std::ostringstream os;
    os << "modal reduction: mode " << i << " has omega^2 = " << w2[i]
       << " < 0; K must be positive semi-definite";
    throw InputError(os.str());
  }
  return w2;
}

SecondOrderSystem Build(const Modes& modes, const Vector& w2, Matrix c_tilde,
                        const SparseMatrix& discrete) {
  if (discrete.rows() != 0) {
    RQ_VERIFY(discrete.rows() == modes.shapes.rows() && discrete.cols() == modes.shapes.rows(),
              "discrete damping must be " << modes.shapes.rows() << " square, got "
                                          << discrete.rows() << " x " << discrete.cols());
    c_tilde += modes.shapes.transpose() * (discrete * modes.shapes);
  }
  return SecondOrderSystem::Modal(w2, c_tilde.sparseView(0.0, 0.0));
}

}  // namespace

RayleighCoefficients RayleighFromTwoFrequencies(double omega1_rad_s, double omega2_rad_s,
                                                double zeta) {
  if (!(omega1_rad_s > 0.0 && omega2_rad_s > omega1_rad_s) || !(zeta >= 0.0)) {
    std::ostringstream os;
    os << "Rayleigh damping: needs 0 < omega_1 < omega_2 and zeta >= 0, got omega_1 = "
       << omega1_rad_s << ", omega_2 = " << omega2_rad_s << ", zeta = " << zeta;
    throw InputError(os.str());
  }
  const double sum = omega1_rad_s + omega2_rad_s;
  return {2.0 * zeta * omega1_rad_s * omega2_rad_s / sum, 2.0 * zeta / sum};
}

SecondOrderSystem ReduceWithRayleigh(const Modes& modes, const RayleighCoefficients& rayleigh,
                                     const SparseMatrix& discrete_damping) {
  const Vector w2 = CleanOmegaSquared(modes);
  Matrix c = Matrix::Zero(w2.size(), w2.size());
  c.diagonal() = rayleigh.mass_per_s + rayleigh.stiffness_s * w2.array();
  return Build(modes, w2, c, discrete_damping);
}

SecondOrderSystem ReduceWithModalDamping(const Modes& modes, const Vector& zeta,
                                         const SparseMatrix& discrete_damping) {
  if (zeta.size() != modes.size()) {
    std::ostringstream os;
    os << "modal damping: expected " << modes.size() << " ratios, got " << zeta.size();
    throw InputError(os.str());
  }
  const Vector w2 = CleanOmegaSquared(modes);
  Matrix c = Matrix::Zero(w2.size(), w2.size());
  c.diagonal() = 2.0 * zeta.array() * w2.array().sqrt();
  return Build(modes, w2, c, discrete_damping);
}

}  // namespace rq::modal
