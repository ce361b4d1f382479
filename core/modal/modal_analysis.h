// core/modal/modal_analysis.h: the lowest modes of a structure and their participation.
//
//   K phi = omega^2 M phi,   phi^T M phi = I,   phi^T K phi = diag(omega^2)        (1)
// solved by shift-and-invert Lanczos on (K - sigma M)^{-1} M with the M inner product
// (Spectra 1.0 SymGEigsShiftSolver, GEigsMode::ShiftInvert; Ericsson & Ruhe (1980)):
// its largest eigenvalues nu = 1 / (omega^2 - sigma) are the omega^2 nearest sigma, so
// for sigma <= 0 (K positive semi-definite) they are the lowest. K - sigma M is factored
// once (Eigen SimplicialLDLT); a zero or tiny pivot means a rigid-body mode or mechanism,
// reported before any iteration. when most modes of a small model are asked for, the
// dense generalized solver (Eigen GeneralizedSelfAdjointEigenSolver) is used instead.
//
// participation along a global direction d, with r_d the unit rigid translation
// (Chopra (2012) §13.2):
//   Gamma_id = phi_i^T M r_d,   M_eff,id = Gamma_id^2,   sum over all i = r_d^T M r_d.   (2)
#pragma once

#include <functional>
#include <string>

#include "core/types.h"

namespace rq::modal {

struct ModalOptions {
  int n_modes = 10;
  // sigma (rad^2/s^2): 0 needs a supported structure; a negative value (e.g. -1e-2 of
  // the expected lowest elastic omega^2) also finds rigid-body modes of a free one.
  double shift_rad2_per_s2 = 0.0;
  double tolerance = 1e-10;   // Spectra's relative Ritz-value tolerance
  int max_iterations = 1000;  // Spectra restarts
  int lanczos_vectors = 0;    // ncv; 0 = max(2 n_modes + 1, 20), at most n
  // names free equation i in messages ("node 12 uy"); "equation i" when empty.
  std::function<std::string(int)> dof_label;
  // SolveModesBelow: called before each further batch, with the modes found so far and the
  // highest of their frequencies (Hz): a long solve (all the modes of a big model) shows
  // progress
  std::function<void(int found, double highest_hz)> on_next_batch;
};

struct Modes {
  Vector omega_squared;  // (n_modes) ascending, rad^2/s^2
  Matrix shapes;         // phi (n_dof x n_modes), mass-normalised

  int size() const { return static_cast<int>(omega_squared.size()); }
  // omega (n_modes), rad/s; tiny negative round-off of rigid-body modes gives 0.
  Vector omega() const;
  Vector frequency_hz() const;
};

// lowest options.n_modes modes of K phi = omega^2 M phi; K, M (n x n) symmetric.
// throws InputError for a singular K - sigma M (naming the DOF), n_modes out of range or
// no convergence.
Modes SolveModes(const SparseMatrix& stiffness, const SparseMatrix& mass,
                 const ModalOptions& options);

struct Participation {
  Matrix gamma;               // Gamma (n_modes x 3), kg (for mass-normalised phi)
  Matrix effective_mass_kg;   // M_eff (n_modes x 3)
  Eigen::Vector3d total_mass_kg = Eigen::Vector3d::Zero();  // r_d^T M r_d on free DOFs
  Eigen::Vector3d fraction = Eigen::Vector3d::Zero();       // sum_i M_eff,id / total_d
};

// eq. (2) for influence r (n_dof x 3), e.g. AssembledStructure::TranslationInfluence().
Participation ComputeParticipation(const Modes& modes, const SparseMatrix& mass,
                                   const Matrix& influence);

}  // namespace rq::modal
