// core/structure/truss_element.h: 2-node 3D axial bar (translational DOFs only).
//
// with c = (xj - xi) / L the unit axis (3) and I the 3 x 3 identity:
//   K = E A / L [ c c^T  -c c^T ; -c c^T  c c^T ]              Cook et al. (2002) ch. 2
//   M = rho A L / 6 [ 2I  I ; I  2I ] (consistent)   or   rho A L / 2 [ I 0 ; 0 I ] (lumped)
//                                                             Cook et al. (2002) ch. 11
// DOF order (6): ux_i, uy_i, uz_i, ux_j, uy_j, uz_j. the rotations of a node carried only
// by trusses have no stiffness: fix them.
#pragma once

#include <Eigen/Core>

#include "core/structure/model.h"

namespace rq::structure {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// unit axis and length of truss `id`; throws InputError naming it for a zero length.
Eigen::Vector3d TrussAxis(int id, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                          double& length_m);

Matrix6 TrussStiffness(const Eigen::Vector3d& axis, double length_m, double e_pa,
                       double area_m2);
Matrix6 TrussMass(double length_m, double rho_kg_per_m3, double area_m2, MassKind kind);

}  // namespace rq::structure
