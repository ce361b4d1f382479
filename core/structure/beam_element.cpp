#include "core/structure/beam_element.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <sstream>

#include "core/verify.h"

namespace rq::structure {
namespace {

using Matrix4 = Eigen::Matrix4d;

// bending stiffness in the x-y plane, DOFs (v1, theta1, v2, theta2).
Matrix4 BendingStiffness(double ei, double phi, double l) {
  const double c = ei / ((1.0 + phi) * l * l * l), l2 = l * l;
  Matrix4 k;
  k << 12, 6 * l, -12, 6 * l,                          //
      6 * l, (4 + phi) * l2, -6 * l, (2 - phi) * l2,   //
      -12, -6 * l, 12, -6 * l,                         //
      6 * l, (2 - phi) * l2, -6 * l, (4 + phi) * l2;
  return c * k;
}

// consistent bending mass in the x-y plane by 4-point Gauss quadrature (exact: the
// integrand is a polynomial of degree 6).
Matrix4 BendingMass(double rho_a, double rho_i, double phi, double l) {
  static constexpr std::array<double, 4> kXi = {0.0694318442029737, 0.3300094782075719,
                                                0.6699905217924281, 0.9305681557970263};
  static constexpr std::array<double, 4> kW = {0.1739274225687269, 0.3260725774312731,
                                               0.3260725774312731, 0.1739274225687269};
  const double mu = 1.0 / (1.0 + phi);
  Matrix4 m = Matrix4::Zero();
  for (int g = 0; g < 4; ++g) {
    const double x = kXi[g], x2 = x * x, x3 = x2 * x;
    Eigen::Vector4d nw(1 - 3 * x2 + 2 * x3 + phi * (1 - x),
                       l * (x - 2 * x2 + x3 + 0.5 * phi * (x - x2)),  //
                       3 * x2 - 2 * x3 + phi * x,
                       l * (-x2 + x3 - 0.5 * phi * (x - x2)));
    Eigen::Vector4d nt(6 * (x2 - x) / l, 1 - 4 * x + 3 * x2 + phi * (1 - x),
                       -6 * (x2 - x) / l, -2 * x + 3 * x2 + phi * x);
    nw *= mu;
    nt *= mu;
    m += kW[g] * l * (rho_a * nw * nw.transpose() + rho_i * nt * nt.transpose());
  }
  return m;
}

double Phi(double e, double i, double g, double shear_area, double l) {
  return shear_area > 0.0 ? 12.0 * e * i / (g * shear_area * l * l) : 0.0;
}

// scatter a 4 x 4 bending block into the 12 x 12 matrix at DOFs idx; sign flips theta
// for the x-z plane (theta_y = -dw/dx).
void Scatter(const Matrix4& b, const std::array<int, 4>& idx, double sign, Matrix12& out) {
  const std::array<double, 4> s = {1.0, sign, 1.0, sign};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(idx[r], idx[c]) += s[r] * s[c] * b(r, c);
}

void ScatterPair(double a, int i, int j, Matrix12& out, double off) {
  out(i, i) += a;
  out(j, j) += a;
  out(i, j) += off * a;
  out(j, i) += off * a;
}

constexpr std::array<int, 4> kXyPlane = {1, 5, 7, 11};
constexpr std::array<int, 4> kXzPlane = {2, 4, 8, 10};

}  // namespace

Eigen::Matrix3d BeamAxes(int id, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                         const Eigen::Vector3d& reference) {
  const Eigen::Vector3d d = xj - xi;
  const double l = d.norm();
  const double scale = std::max(xi.norm(), xj.norm());
  if (!(l > 1e-12 * scale) || l == 0.0) {
    std::ostringstream os;
    os << "beam " << id << ": zero length (its nodes are at the same point)";
    throw InputError(os.str());
  }
  const Eigen::Vector3d x = d / l;
  const Eigen::Vector3d zc = x.cross(reference);
  if (!(zc.norm() > 1e-6 * reference.norm()) || reference.norm() == 0.0) {
    std::ostringstream os;
    os << "beam " << id << ": reference vector (" << reference.transpose()
       << ") is zero or parallel to the beam axis (" << x.transpose()
       << "); give one that is not";
    throw InputError(os.str());
  }
  const Eigen::Vector3d z = zc.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  return r;
}

Matrix12 BeamLocalStiffness(const BeamProperties& p) {
  const Section& s = p.section;
  const double l = p.length_m;
  Matrix12 k = Matrix12::Zero();
  ScatterPair(p.E * s.area_m2 / l, 0, 6, k, -1.0);
  ScatterPair(p.G * s.j_m4 / l, 3, 9, k, -1.0);
  const double phi_y = Phi(p.E, s.iz_m4, p.G, s.shear_area_y_m2, l);
  const double phi_z = Phi(p.E, s.iy_m4, p.G, s.shear_area_z_m2, l);
  Scatter(BendingStiffness(p.E * s.iz_m4, phi_y, l), kXyPlane, 1.0, k);
  Scatter(BendingStiffness(p.E * s.iy_m4, phi_z, l), kXzPlane, -1.0, k);
  return k;
}

Matrix12 BeamLocalMass(const BeamProperties& p, MassKind kind) {
  const Section& s = p.section;
  const double l = p.length_m, m = p.rho * s.area_m2 * l;
  const double ip = s.iy_m4 + s.iz_m4;
  Matrix12 out = Matrix12::Zero();
  if (kind == MassKind::kLumped) {
    for (int node = 0; node < 2; ++node) {
      const int o = 6 * node;
      for (int d = 0; d < 3; ++d) out(o + d, o + d) = m / 2.0;
      out(o + 3, o + 3) = p.rho * ip * l / 2.0;
      out(o + 4, o + 4) = out(o + 5, o + 5) = m * l * l / 78.0;
    }
    return out;
  }
  ScatterPair(m / 3.0, 0, 6, out, 0.5);
  ScatterPair(p.rho * ip * l / 3.0, 3, 9, out, 0.5);
  const bool timo_y = s.shear_area_y_m2 > 0.0, timo_z = s.shear_area_z_m2 > 0.0;
  const double phi_y = Phi(p.E, s.iz_m4, p.G, s.shear_area_y_m2, l);
  const double phi_z = Phi(p.E, s.iy_m4, p.G, s.shear_area_z_m2, l);
  const double rho_a = p.rho * s.area_m2;
  Scatter(BendingMass(rho_a, timo_y ? p.rho * s.iz_m4 : 0.0, phi_y, l), kXyPlane, 1.0, out);
  Scatter(BendingMass(rho_a, timo_z ? p.rho * s.iy_m4 : 0.0, phi_z, l), kXzPlane, -1.0, out);
  return out;
}

Matrix12 BeamToGlobal(const Matrix12& local, const Eigen::Matrix3d& axes) {
  Matrix12 t = Matrix12::Zero();
  for (int b = 0; b < 4; ++b) t.block<3, 3>(3 * b, 3 * b) = axes;
  return t.transpose() * local * t;
}

}  // namespace rq::structure
