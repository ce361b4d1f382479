#include "core/modal/mode_selection.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/verify.h"

namespace rq::modal {

Modes SolveModesBelow(const SparseMatrix& stiffness, const SparseMatrix& mass, double f_max_hz,
                      ModalOptions options) {
  if (!(f_max_hz > 0) || !std::isfinite(f_max_hz)) {
    std::ostringstream os;
    os << "f_max_hz: expected a frequency > 0, got " << f_max_hz;
    throw InputError(os.str());
  }
  const int n = static_cast<int>(stiffness.rows());
  const double w2_max = std::pow(2.0 * std::numbers::pi * f_max_hz, 2);
  options.n_modes = std::clamp(options.n_modes, 1, n);
  for (;;) {
    Modes modes = SolveModes(stiffness, mass, options);
    const int found = modes.size();
    if (modes.omega_squared[found - 1] > w2_max || found == n) {
      int keep = 0;
      while (keep < found && modes.omega_squared[keep] <= w2_max) ++keep;
      keep = std::max(keep, 1);
      modes.omega_squared.conservativeResize(keep);
      modes.shapes.conservativeResize(Eigen::NoChange, keep);
      return modes;
    }
    options.n_modes = std::min(n, 2 * found);
    if (options.on_next_batch)
      options.on_next_batch(found, std::sqrt(std::max(0.0, modes.omega_squared[found - 1])) /
                                       (2.0 * std::numbers::pi));
  }
}

StaticCheck CheckStaticDeflection(const SparseMatrix& stiffness, const Modes& modes,
                                  const Vector& load) {
  RQ_VERIFY(load.size() == stiffness.rows(),
            "load has " << load.size() << " entries, K " << stiffness.rows());
  for (int i = 0; i < modes.size(); ++i)
    if (!(modes.omega_squared[i] > 0)) {
      std::ostringstream os;
      os << "static check: mode " << i + 1 << " has omega^2 = " << modes.omega_squared[i]
         << " (a rigid-body mode): a free structure has no static deflection";
      throw InputError(os.str());
    }
  StaticCheck c;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(stiffness);
  if (ldlt.info() != Eigen::Success)
    throw InputError("static check: K is singular (the structure is not supported)");
  c.full = ldlt.solve(load);
  const Vector modal_load = modes.shapes.transpose() * load;
  c.reduced = modes.shapes * modal_load.cwiseQuotient(modes.omega_squared);
  Eigen::Index peak = 0;
  c.full.cwiseAbs().maxCoeff(&peak);
  const double u = c.full[peak];
  c.relative_error_at_peak = u != 0 ? std::fabs(c.reduced[peak] - u) / std::fabs(u) : 0.0;
  return c;
}

}  // namespace rq::modal
