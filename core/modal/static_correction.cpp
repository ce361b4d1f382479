#include "core/modal/static_correction.h"

#include <cmath>
#include <sstream>

#include "core/verify.h"

namespace rq::modal {
namespace {

// a pivot of K below this fraction of its diagonal entry is taken as zero (a mechanism),
// as in modal_analysis.cpp for K - sigma M.
constexpr double kStaticPivotTolerance = 1e-10;

std::string Label(const std::function<std::string(int)>& label, int i) {
  if (label) return label(i);
  std::ostringstream os;
  os << "equation " << i;
  return os.str();
}

double RelativeError(double got, double want) {
  return want != 0.0 ? std::fabs(got - want) / std::fabs(want) : std::fabs(got);
}

}  // namespace

StaticCorrection::StaticCorrection(const SparseMatrix& stiffness, const Modes& modes,
                                   const std::function<std::string(int)>& dof_label)
    : phi_(modes.shapes) {
  const Eigen::Index n = stiffness.rows();
  RQ_VERIFY(stiffness.cols() == n, "K is " << n << " x " << stiffness.cols());
  if (modes.shapes.rows() != n) {
    std::ostringstream os;
    os << "static correction: the modes have " << modes.shapes.rows() << " rows, K " << n;
    throw InputError(os.str());
  }
  inverse_omega2_.resize(modes.size());
  for (int i = 0; i < modes.size(); ++i) {
    if (!(modes.omega_squared[i] > 0)) {
      std::ostringstream os;
      os << "static correction: mode " << i + 1 << " has omega^2 = " << modes.omega_squared[i]
         << " rad^2/s^2 (a rigid-body mode): a free structure has no static deflection";
      throw InputError(os.str());
    }
    inverse_omega2_[i] = 1.0 / modes.omega_squared[i];
  }
  ldlt_.compute(stiffness);
  if (ldlt_.info() != Eigen::Success)
    throw InputError("static correction: K could not be factored (the structure is not supported)");
  // pivots in the factor's order: row k of P K P^T is original row i with P(i) = k
  const Vector d = ldlt_.vectorD();
  const auto& p = ldlt_.permutationP().indices();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double pivot = d[p[i]], diag = stiffness.coeff(i, i);
    if (!(pivot > kStaticPivotTolerance * std::fabs(diag))) {
      std::ostringstream os;
      os << "static correction: K has a pivot " << pivot << " (diagonal " << diag << ") at "
         << Label(dof_label, static_cast<int>(i))
         << ": the structure is not supported or has a mechanism there";
      throw InputError(os.str());
    }
  }
}

Vector StaticCorrection::Full(const Vector& load) const {
  RQ_VERIFY(load.size() == size(), "load has " << load.size() << " entries, K " << size());
  return ldlt_.solve(load);
}

Vector StaticCorrection::Modal(const Vector& load) const {
  RQ_VERIFY(load.size() == size(), "load has " << load.size() << " entries, K " << size());
  const Vector eta = (phi_.transpose() * load).cwiseProduct(inverse_omega2_);
  return phi_ * eta;
}

Vector StaticCorrection::Correction(const Vector& load) const { return Full(load) - Modal(load); }

Matrix StaticCorrection::ResidualFlexibility(const Matrix& a) const {
  RQ_VERIFY(a.rows() == size(), "observation has " << a.rows() << " rows, K " << size());
  const Matrix ka = ldlt_.solve(a);
  const Matrix pa = phi_.transpose() * a;  // (m x k)
  Matrix g = a.transpose() * ka - pa.transpose() * inverse_omega2_.asDiagonal() * pa;
  return 0.5 * (g + g.transpose());
}

StaticCorrectionReport ReportStaticCorrection(const StaticCorrection& correction,
                                              const Vector& load, const Vector& observation) {
  RQ_VERIFY(observation.size() == 0 || observation.size() == load.size(),
            "observation has " << observation.size() << " entries, the load " << load.size());
  StaticCorrectionReport r;
  r.check.full = correction.Full(load);
  r.check.reduced = correction.Modal(load);
  r.corrected = r.check.reduced + correction.Correction(load);
  // the peak error of mode_selection.h's StaticCheck
  Eigen::Index peak = 0;
  r.check.full.cwiseAbs().maxCoeff(&peak);
  r.check.relative_error_at_peak = RelativeError(r.check.reduced[peak], r.check.full[peak]);

  const double norm = load.norm();
  const Vector a = observation.size() ? observation : (norm > 0 ? Vector(load / norm) : load);
  r.full = a.dot(r.check.full);
  r.reduced = a.dot(r.check.reduced);
  r.with_correction = a.dot(r.corrected);
  r.error_without = RelativeError(r.reduced, r.full);
  r.error_with = RelativeError(r.with_correction, r.full);
  return r;
}

}  // namespace rq::modal
