// core/modal/modal_reduction.h: the reduced modal system of a structure (seed eq. 9-12).
//
// with q = phi eta and the mass-normalised modes of modal_analysis.h,
//   eta'' + C~ eta' + diag(omega^2) eta = phi^T f,   C~ = phi^T C phi                (1)
// Rayleigh damping C = a M + b K gives C~ = a I + b diag(omega^2) exactly; with equal
// ratios zeta at omega_1 and omega_2                     Chopra (2012) §11.4:
//   a = 2 zeta omega_1 omega_2 / (omega_1 + omega_2),   b = 2 zeta / (omega_1 + omega_2).
// modal damping ratios give C~ = diag(2 zeta_i omega_i). discrete dashpots C_d (the
// structure's ground dashpots) add phi^T C_d phi, generally non-diagonal.
#pragma once

#include "core/modal/modal_analysis.h"
#include "core/second_order_system.h"

namespace rq::modal {

struct RayleighCoefficients {
  double mass_per_s = 0.0;  // a
  double stiffness_s = 0.0;  // b
};

// a, b giving ratio zeta at omega_1 and omega_2 (rad/s, 0 < omega_1 < omega_2).
RayleighCoefficients RayleighFromTwoFrequencies(double omega1_rad_s, double omega2_rad_s,
                                                double zeta);

// SecondOrderSystem::Modal(omega^2, C~) with Rayleigh damping; discrete_damping (n_dof x
// n_dof) may be empty (0 x 0).
SecondOrderSystem ReduceWithRayleigh(const Modes& modes, const RayleighCoefficients& rayleigh,
                                     const SparseMatrix& discrete_damping = SparseMatrix());

// the same with modal damping ratios zeta (n_modes).
SecondOrderSystem ReduceWithModalDamping(const Modes& modes, const Vector& zeta,
                                         const SparseMatrix& discrete_damping = SparseMatrix());

}  // namespace rq::modal
