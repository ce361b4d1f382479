// core/structure/beam_element.h: 2-node 3D frame beam, Euler-Bernoulli or Timoshenko.
//
// local DOFs (12) per node: u, v, w, theta_x, theta_y, theta_z.
// axial and torsion: K = (EA/L, GJ/L) [1 -1; -1 1], M = rho (A, Ip) L / 6 [2 1; 1 2],
//   Ip = Iy + Iz (polar moment of the section, the rotary inertia in torsion).
// bending in the x-y plane (v, theta_z; I = Iz, As = Ay), with phi = 12 E I / (G As L^2)
// (phi = 0 when As = 0, Euler-Bernoulli)                  Przemieniecki (1968) ch. 5:
//   K = E I / ((1 + phi) L^3) [ 12    6L          -12   6L
//                               6L    (4+phi)L^2  -6L   (2-phi)L^2
//                              -12   -6L           12  -6L
//                               6L    (2-phi)L^2  -6L   (4+phi)L^2 ]
// bending in the x-z plane (w, theta_y; I = Iy, As = Az): the same with theta -> -theta_y.
// consistent mass M = L ∫0^1 (rho A Nw^T Nw + rho I_r Nt^T Nt) dxi with the shape
// functions of the exact static Timoshenko solution (mu = 1 / (1 + phi), xi = x / L)
//                                                       Friedman & Kosmatka (1993):
//   Nw = mu [1 - 3xi^2 + 2xi^3 + phi(1-xi),  L(xi - 2xi^2 + xi^3 + phi/2 (xi - xi^2)),
//            3xi^2 - 2xi^3 + phi xi,         L(-xi^2 + xi^3 - phi/2 (xi - xi^2))]
//   Nt = mu [6(xi^2 - xi)/L,  1 - 4xi + 3xi^2 + phi(1-xi),  -6(xi^2 - xi)/L,  -2xi + 3xi^2 + phi xi]
// I_r = I for Timoshenko (shear and rotary inertia belong together), 0 for Euler-Bernoulli,
// which reproduces the classical rho A L / 420 [156 22L 54 -13L; ...] matrix.
// lumped mass (HRZ diagonal scaling of the consistent matrix, Cook et al. (2002) ch. 11):
//   m/2 per node in u, v, w; rho Ip L / 2 in theta_x; m L^2 / 78 in theta_y, theta_z.
// global matrices: K_g = T^T K T, T = diag(R, R, R, R), R rows = local axes in global.
#pragma once

#include <Eigen/Core>

#include "core/structure/model.h"

namespace rq::structure {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

struct BeamProperties {
  double length_m = 0.0;
  double E = 0.0, G = 0.0, rho = 0.0;  // Pa, Pa, kg/m^3
  Section section;
};

// local axes R (3 x 3, rows x, y, z in global) of a beam from xi to xj; throws InputError
// naming beam `id` for a zero length or a reference vector parallel to (or zero along) x.
Eigen::Matrix3d BeamAxes(int id, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                         const Eigen::Vector3d& reference);

// local 12 x 12 stiffness and mass.
Matrix12 BeamLocalStiffness(const BeamProperties& p);
Matrix12 BeamLocalMass(const BeamProperties& p, MassKind kind);

// T^T A T for the 12 x 12 local matrix A and axes R.
Matrix12 BeamToGlobal(const Matrix12& local, const Eigen::Matrix3d& axes);

}  // namespace rq::structure
