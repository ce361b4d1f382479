// core/modal/mode_selection.h: which modes to keep, and what the kept modes miss.
//
// modes below a frequency: the lowest modes are found in growing batches (SolveModes)
// until the highest one found exceeds f_max, and those at or below f_max are kept.
//
// static check of a reduced model under a load F (n) (seed eq. 9-10 at rest):
//   u_full = K^-1 F,   u_red = phi diag(omega^-2) phi^T F,
// the deflection the kept modes give against the full model's; the residual
// u_full - u_red is what a static (mode-acceleration) correction would add.
#pragma once

#include "core/modal/modal_analysis.h"

namespace rq::modal {

// all modes with f <= f_max_hz (at least one); options.n_modes is the first batch.
Modes SolveModesBelow(const SparseMatrix& stiffness, const SparseMatrix& mass, double f_max_hz,
                      ModalOptions options);

struct StaticCheck {
  Vector full;     // u_full (n)
  Vector reduced;  // u_red (n)
  // |u_red - u_full| / |u_full| at the DOF of the largest |u_full|
  double relative_error_at_peak = 0.0;
};

// throws InputError when a kept mode has omega^2 <= 0 (a free structure) or K is singular.
StaticCheck CheckStaticDeflection(const SparseMatrix& stiffness, const Modes& modes,
                                  const Vector& load);

}  // namespace rq::modal
