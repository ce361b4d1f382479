#include "core/modal/modal_analysis.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/verify.h"

namespace rq::modal {
namespace {

// pivots of K - sigma M below this fraction of their diagonal entry are taken as zero:
// a well-posed frame mesh keeps d_k / A_kk above ~1e-8 (a pivot shrinks at most like
// the inverse cube of the number of elements along a chain), while a mechanism leaves
// round-off, ~1e-16 times the condition growth.
constexpr double kPivotTolerance = 1e-10;

std::string Label(const ModalOptions& o, int i) {
  if (o.dof_label) return o.dof_label(i);
  return "equation " + std::to_string(i);
}

// y = (K - sigma M)^{-1} x for Spectra, on one SimplicialLDLT factorization.
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  ShiftInvertLdlt(const SparseMatrix& k, const SparseMatrix& m, const ModalOptions& o)
      : k_(k), m_(m), o_(o) {}

  Eigen::Index rows() const { return k_.rows(); }
  Eigen::Index cols() const { return k_.cols(); }

  // factor K - sigma M and check its pivots; Spectra calls it with the same sigma.
  void set_shift(double sigma) {
    if (factored_ && sigma == sigma_) return;
    sigma_ = sigma;
    const SparseMatrix a = k_ - sigma * m_;
    std::ostringstream os;
    os << "modal analysis: K - sigma M (sigma = " << sigma << " rad^2/s^2) ";
    const char* advice =
        ": the structure has a rigid-body mode or a mechanism (a DOF, or a group of DOFs, "
        "without stiffness); fix more DOFs, or pass a negative shift to compute the "
        "rigid-body modes";
    for (int i = 0; i < a.rows(); ++i)
      if (a.coeff(i, i) == 0.0) {
        os << "has a zero diagonal at " << Label(o_, i) << advice;
        throw InputError(os.str());
      }
    ldlt_.compute(a);
    if (ldlt_.info() != Eigen::Success) {
      os << "could not be factored" << advice;
      throw InputError(os.str());
    }
    // P A P^T = L D L^T: pivot k belongs to original row j with P(j) = k
    const Vector d = ldlt_.vectorD();
    const auto& p = ldlt_.permutationP().indices();
    for (int j = 0; j < a.rows(); ++j) {
      const double pivot = d[p[j]], diag = a.coeff(j, j);
      const bool bad = sigma <= 0.0 ? !(pivot > kPivotTolerance * diag)
                                    : !(std::abs(pivot) > kPivotTolerance * std::abs(diag));
      if (bad) {
        os << "is singular at " << Label(o_, j) << " (pivot " << pivot << " against diagonal "
           << diag << ")" << advice;
        throw InputError(os.str());
      }
    }
    factored_ = true;
  }

  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Vector> x(x_in, rows());
    Eigen::Map<Vector> y(y_out, rows());
    y = ldlt_.solve(x);
  }

 private:
  const SparseMatrix& k_;
  const SparseMatrix& m_;
  const ModalOptions& o_;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  double sigma_ = 0.0;
  bool factored_ = false;
};

// sort ascending and M-orthonormalise (modified Gram-Schmidt in the M inner product,
// which also separates the vectors of repeated eigenvalues).
Modes Finish(const Vector& lambda, const Matrix& vectors, const SparseMatrix& m, int n_modes) {
  std::vector<int> order(lambda.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda[a] < lambda[b]; });
  Modes out;
  out.omega_squared.resize(n_modes);
  out.shapes.resize(vectors.rows(), n_modes);
  // M phi_j of the finished modes: phi_j^T M v = (M phi_j) . v, since M is symmetric,
  // so each mode costs one product with M instead of one per earlier mode.
  Matrix m_shapes(vectors.rows(), n_modes);
  for (int i = 0; i < n_modes; ++i) {
    out.omega_squared[i] = lambda[order[i]];
    Vector v = vectors.col(order[i]);
    for (int j = 0; j < i; ++j) v -= m_shapes.col(j).dot(v) * out.shapes.col(j);
    Vector mv = m * v;
    const double norm2 = v.dot(mv);
    if (!(norm2 > 0.0)) {
      // reachable by input: a structure with mass on fewer DOFs than the modes asked for
      std::ostringstream os;
      os << "modal analysis: mode " << i + 1 << " of the " << n_modes << " asked for has no mass (phi^T M phi = "
         << norm2 << "): the mass matrix has fewer DOFs with mass than that (a density of 0, masses "
         << "on few nodes); ask for fewer modes, or give the structure its mass";
      throw InputError(os.str());
    }
    const double scale = 1.0 / std::sqrt(norm2);
    out.shapes.col(i) = v * scale;
    m_shapes.col(i) = mv * scale;
  }
  return out;
}

}  // namespace

Vector Modes::omega() const { return omega_squared.cwiseMax(0.0).cwiseSqrt(); }

Vector Modes::frequency_hz() const { return omega() / (2.0 * std::numbers::pi); }

Modes SolveModes(const SparseMatrix& stiffness, const SparseMatrix& mass,
                 const ModalOptions& options) {
  const int n = static_cast<int>(stiffness.rows());
  RQ_VERIFY(stiffness.cols() == n && mass.rows() == n && mass.cols() == n,
            "K and M must both be " << n << " x " << n);
  if (options.n_modes < 1 || options.n_modes > n) {
    std::ostringstream os;
    os << "modal analysis: n_modes must be in 1.." << n << " (the free DOFs), got "
       << options.n_modes;
    throw InputError(os.str());
  }
  const int nev = options.n_modes;
  // factor (and check) K - sigma M before anything else, for both paths
  ShiftInvertLdlt op(stiffness, mass, options);
  op.set_shift(options.shift_rad2_per_s2);

  int ncv = options.lanczos_vectors > 0 ? options.lanczos_vectors : std::max(2 * nev + 1, 20);
  ncv = std::min(ncv, n);
  if (ncv <= nev) {
    // dense generalized problem: small models, or (nearly) all modes
    const Matrix kd(stiffness), md(mass);
    Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(kd, md);
    if (es.info() != Eigen::Success) {
      std::ostringstream os;
      os << "modal analysis: the dense solver for " << nev << " of " << n
         << " modes needs a positive definite M (no massless DOFs); ask for at most "
         << (n - 1) / 2 << " modes to use the shift-invert solver";
      throw InputError(os.str());
    }
    return Finish(es.eigenvalues(), es.eigenvectors(), mass, nev);
  }

  using BOp = Spectra::SparseSymMatProd<double>;
  BOp bop(mass);
  Spectra::SymGEigsShiftSolver<ShiftInvertLdlt, BOp, Spectra::GEigsMode::ShiftInvert> solver(
      op, bop, nev, ncv, options.shift_rad2_per_s2);
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                   Spectra::SortRule::SmallestAlge);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // Spectra throws when the Lanczos values overflow ("TridiagEigen: eigen decomposition
    // failed", a modulus of 1e200 Pa) or vanish ("initial residual vector cannot be zero",
    // no mass at all): reachable by input, so a refusal, not a crash
    std::ostringstream os;
    os << "modal analysis: the eigensolver failed (" << e.what() << "): the stiffness and mass "
       << "span a range it cannot handle (a modulus, spring or mass far beyond any structure's, "
       << "or no mass at all)";
    throw InputError(os.str());
  }
  if (solver.info() != Spectra::CompInfo::Successful) {
    std::ostringstream os;
    os << "modal analysis: shift-invert Lanczos did not converge to " << nev << " modes in "
       << options.max_iterations << " restarts with " << ncv
       << " Lanczos vectors (tolerance " << options.tolerance
       << "); raise max_iterations or lanczos_vectors";
    throw InputError(os.str());
  }
  return Finish(solver.eigenvalues(), solver.eigenvectors(), mass, nev);
}

Participation ComputeParticipation(const Modes& modes, const SparseMatrix& mass,
                                   const Matrix& influence) {
  RQ_VERIFY(influence.rows() == mass.rows() && influence.cols() == 3,
            "influence must be " << mass.rows() << " x 3, got " << influence.rows() << " x "
                                 << influence.cols());
  RQ_VERIFY(modes.shapes.rows() == mass.rows(),
            "mode shapes have " << modes.shapes.rows() << " rows, M has " << mass.rows());
  const Matrix mr = mass * influence;  // (n_dof x 3)
  Participation p;
  p.gamma = modes.shapes.transpose() * mr;
  p.effective_mass_kg = p.gamma.cwiseAbs2();
  for (int d = 0; d < 3; ++d) {
    p.total_mass_kg[d] = influence.col(d).dot(mr.col(d));
    p.fraction[d] = p.total_mass_kg[d] > 0.0
                        ? p.effective_mass_kg.col(d).sum() / p.total_mass_kg[d]
                        : 0.0;
  }
  return p;
}

}  // namespace rq::modal
