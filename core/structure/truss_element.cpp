#include "core/structure/truss_element.h"

#include <sstream>

#include "core/verify.h"

namespace rq::structure {

Eigen::Vector3d TrussAxis(int id, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                          double& length_m) {
  const Eigen::Vector3d d = xj - xi;
  length_m = d.norm();
  if (!(length_m > 1e-12 * std::max(xi.norm(), xj.norm())) || length_m == 0.0) {
    std::ostringstream os;
    os << "truss " << id << ": zero length (its nodes are at the same point)";
    throw InputError(os.str());
  }
  return d / length_m;
}

Matrix6 TrussStiffness(const Eigen::Vector3d& axis, double length_m, double e_pa,
                       double area_m2) {
  const Eigen::Matrix3d cc = e_pa * area_m2 / length_m * axis * axis.transpose();
  Matrix6 k;
  k << cc, -cc, -cc, cc;
  return k;
}

Matrix6 TrussMass(double length_m, double rho_kg_per_m3, double area_m2, MassKind kind) {
  const double m = rho_kg_per_m3 * area_m2 * length_m;
  const Eigen::Matrix3d i = Eigen::Matrix3d::Identity();
  Matrix6 out;
  if (kind == MassKind::kLumped)
    out << m / 2 * i, 0 * i, 0 * i, m / 2 * i;
  else
    out << m / 3 * i, m / 6 * i, m / 6 * i, m / 3 * i;
  return out;
}

}  // namespace rq::structure
