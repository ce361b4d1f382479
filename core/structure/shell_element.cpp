// the 4-node flat shell: membrane Q4 + incompatible modes + Hughes-Brezzi drilling, MITC4
// plate, consistent/lumped mass; equations and sources in shell_element.h.
#include "core/structure/shell_element.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <sstream>

#include "core/verify.h"

namespace rq::structure {
namespace {

constexpr double kGaussPoint = 0.57735026918962576;  // 1 / sqrt(3), weight 1
constexpr std::array<double, 4> kXiNode = {-1.0, 1.0, 1.0, -1.0};
constexpr std::array<double, 4> kEtaNode = {-1.0, -1.0, 1.0, 1.0};
constexpr double kShearCorrection = 5.0 / 6.0;

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Row12 = Eigen::Matrix<double, 1, 12>;
using Matrix16 = Eigen::Matrix<double, 16, 16>;

[[noreturn]] void FailShell(const std::ostringstream& os) { throw InputError(os.str()); }

// the element in its own plane.
struct Frame {
  Eigen::Matrix3d rotation;               // rows e1, e2, e3 (global components)
  std::array<Eigen::Vector2d, 4> xy;      // projected corners in (e1, e2), m
  std::array<Eigen::Vector3d, 4> offset;  // projected minus actual corner (global), m
};

// bilinear shape functions and their natural derivatives at (xi, eta).
struct Shape {
  Eigen::Vector4d n, dxi, deta;
};

Shape ShapeAt(double xi, double eta) {
  Shape s;
  for (int i = 0; i < 4; ++i) {
    s.n[i] = 0.25 * (1 + kXiNode[i] * xi) * (1 + kEtaNode[i] * eta);
    s.dxi[i] = 0.25 * kXiNode[i] * (1 + kEtaNode[i] * eta);
    s.deta[i] = 0.25 * kEtaNode[i] * (1 + kXiNode[i] * xi);
  }
  return s;
}

// J = [x,xi y,xi; x,eta y,eta].
Eigen::Matrix2d Jacobian(const Shape& s, const Frame& f) {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 4; ++i) {
    j.row(0) += s.dxi[i] * f.xy[i].transpose();
    j.row(1) += s.deta[i] * f.xy[i].transpose();
  }
  return j;
}

Frame MakeFrame(int id, const std::array<Eigen::Vector3d, 4>& x) {
  for (int k = 0; k < 4; ++k)
    if (!x[k].allFinite()) {
      std::ostringstream os;
      os << "shell " << id << ": node " << k << " has a non-finite coordinate";
      FailShell(os);
    }
  const Eigen::Vector3d d02 = x[2] - x[0], d13 = x[3] - x[1];
  const Eigen::Vector3d n = d02.cross(d13);
  const double scale2 = d02.squaredNorm() + d13.squaredNorm();
  if (!(n.norm() > 1e-10 * scale2)) {
    std::ostringstream os;
    os << "shell " << id << " is degenerate: its diagonals (x2 - x0) x (x3 - x1) span an area of "
       << 0.5 * n.norm() << " m^2 (coincident, collinear or crossed nodes)";
    FailShell(os);
  }
  Frame f;
  const Eigen::Vector3d e3 = n.normalized();
  const Eigen::Vector3d c = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  const double area = 0.5 * n.norm();  // projected area of any planar quad
  double warp = 0.0;
  int worst = 0;
  for (int k = 0; k < 4; ++k) {
    const double h = (x[k] - c).dot(e3);
    f.offset[k] = -h * e3;
    if (std::abs(h) > warp) {
      warp = std::abs(h);
      worst = k;
    }
  }
  if (warp > kShellMaxWarp * std::sqrt(area)) {
    std::ostringstream os;
    os << "shell " << id << " is warped: node " << worst << " lies " << warp
       << " m off the mean plane, " << warp / std::sqrt(area) << " of sqrt(area) (at most "
       << kShellMaxWarp << "); split it or flatten it";
    FailShell(os);
  }
  const Eigen::Vector3d d01 = x[1] - x[0];
  const Eigen::Vector3d e1 = (d01 - d01.dot(e3) * e3).normalized();
  const Eigen::Vector3d e2 = e3.cross(e1);
  f.rotation.row(0) = e1;
  f.rotation.row(1) = e2;
  f.rotation.row(2) = e3;
  for (int k = 0; k < 4; ++k) f.xy[k] = Eigen::Vector2d((x[k] - c).dot(e1), (x[k] - c).dot(e2));
  // det J is bilinear in (xi, eta): positive at the four corners <=> positive everywhere
  // (so at every Gauss point); a corner with det J <= 0 is a re-entrant (concave) corner,
  // a collapsed edge or nodes out of order.
  for (int k = 0; k < 4; ++k) {
    const double det = Jacobian(ShapeAt(kXiNode[k], kEtaNode[k]), f).determinant();
    if (!(det > 1e-8 * 0.25 * area)) {
      std::ostringstream os;
      os << "shell " << id << " is badly shaped: det J = " << det << " m^2 <= 0 at node " << k
         << " (concave, collapsed or nodes not in order round the element)";
      FailShell(os);
    }
  }
  return f;
}

void CheckProperties(int id, const ShellProperties& p, const ShellOptions& o) {
  std::ostringstream os;
  os << "shell " << id << ": ";
  if (!(p.E > 0.0))
    os << "Young's modulus " << p.E << " Pa must be positive";
  else if (!(p.nu > -1.0 && p.nu < 0.5))
    os << "Poisson ratio " << p.nu << " must lie in (-1, 0.5)";
  else if (!(p.rho >= 0.0))
    os << "density " << p.rho << " kg/m^3 must be >= 0";
  else if (!(p.thickness_m > 0.0))
    os << "thickness " << p.thickness_m << " m must be positive";
  else if (!(o.drilling_penalty_over_G > 0.0))
    os << "drilling penalty gamma/G " << o.drilling_penalty_over_G << " must be positive";
  else
    return;
  FailShell(os);
}

// plane-stress modulus matrix C (Pa) without the thickness.
Eigen::Matrix3d PlaneStress(double e, double nu) {
  Eigen::Matrix3d c;
  c << 1, nu, 0, nu, 1, 0, 0, 0, 0.5 * (1 - nu);
  return e / (1 - nu * nu) * c;
}

// cartesian derivatives [N,x; N,y] (2 x 4) from the natural ones.
Eigen::Matrix<double, 2, 4> CartesianDerivatives(const Shape& s, const Eigen::Matrix2d& j) {
  Eigen::Matrix<double, 2, 4> nat;
  nat.row(0) = s.dxi.transpose();
  nat.row(1) = s.deta.transpose();
  return j.inverse() * nat;
}

// membrane strain rows (3 x 16) and drilling row (1 x 16) at (xi, eta), DOFs
// (u_i, v_i, theta_i) for i = 0..3 then the incompatible a1..a4.
struct MembraneRows {
  Eigen::Matrix<double, 3, 16> b = Eigen::Matrix<double, 3, 16>::Zero();
  Eigen::Matrix<double, 1, 16> drill = Eigen::Matrix<double, 1, 16>::Zero();
  double det_j = 0.0;
};

MembraneRows MembraneAt(const Frame& f, double xi, double eta) {
  MembraneRows r;
  const Shape s = ShapeAt(xi, eta);
  const Eigen::Matrix2d j = Jacobian(s, f);
  r.det_j = j.determinant();
  const Eigen::Matrix<double, 2, 4> d = CartesianDerivatives(s, j);
  for (int i = 0; i < 4; ++i) {
    const int u = 3 * i, v = 3 * i + 1, t = 3 * i + 2;
    r.b(0, u) = d(0, i);
    r.b(1, v) = d(1, i);
    r.b(2, u) = d(1, i);
    r.b(2, v) = d(0, i);
    r.drill(t) = s.n[i];
    r.drill(u) = 0.5 * d(1, i);
    r.drill(v) = -0.5 * d(0, i);
  }
  // incompatible modes P1 = 1 - xi^2, P2 = 1 - eta^2 with the centre Jacobian J0.
  const Eigen::Matrix2d j0 = Jacobian(ShapeAt(0.0, 0.0), f);
  const double ratio = j0.determinant() / r.det_j;
  Eigen::Matrix2d nat;  // columns: natural gradients of P1, P2
  nat << -2 * xi, 0, 0, -2 * eta;
  const Eigen::Matrix2d dp = ratio * j0.inverse() * nat;  // columns: [P,x; P,y]
  for (int k = 0; k < 2; ++k) {
    const int au = 12 + k, av = 14 + k;
    r.b(0, au) = dp(0, k);
    r.b(1, av) = dp(1, k);
    r.b(2, au) = dp(1, k);
    r.b(2, av) = dp(0, k);
    r.drill(au) = 0.5 * dp(1, k);
    r.drill(av) = -0.5 * dp(0, k);
  }
  return r;
}

// condensed membrane stiffness (12 x 12), DOFs (u_i, v_i, theta_i).
Matrix12 MembraneStiffness(const Frame& f, const ShellProperties& p, const ShellOptions& o) {
  const Eigen::Matrix3d c = p.thickness_m * PlaneStress(p.E, p.nu);
  const double gamma_t = o.drilling_penalty_over_G * p.E / (2 * (1 + p.nu)) * p.thickness_m;
  Matrix16 k = Matrix16::Zero();
  for (double xi : {-kGaussPoint, kGaussPoint})
    for (double eta : {-kGaussPoint, kGaussPoint}) {
      const MembraneRows r = MembraneAt(f, xi, eta);
      k += r.det_j * (r.b.transpose() * c * r.b + gamma_t * r.drill.transpose() * r.drill);
    }
  const Matrix12 kcc = k.topLeftCorner<12, 12>();
  if (!o.incompatible_modes) return kcc;
  const Eigen::Matrix<double, 12, 4> kca = k.topRightCorner<12, 4>();
  const Eigen::Matrix4d kaa = k.bottomRightCorner<4, 4>();
  const Eigen::LLT<Eigen::Matrix4d> llt(kaa);
  RQ_VERIFY(llt.info() == Eigen::Success, "incompatible-mode block not positive definite");
  return kcc - kca * llt.solve(kca.transpose());
}

// covariant transverse shear row e_xi (dir 0) or e_eta (dir 1) at (xi, eta), DOFs
// (w_i, theta_x,i, theta_y,i): e = w,dir + x,dir theta_y - y,dir theta_x.
Row12 CovariantShear(const Frame& f, double xi, double eta, int dir) {
  const Shape s = ShapeAt(xi, eta);
  const Eigen::Matrix2d j = Jacobian(s, f);
  const Eigen::Vector4d& dn = dir == 0 ? s.dxi : s.deta;
  const double xd = j(dir, 0), yd = j(dir, 1);
  Row12 r;
  for (int i = 0; i < 4; ++i) {
    r(3 * i) = dn[i];
    r(3 * i + 1) = -s.n[i] * yd;
    r(3 * i + 2) = s.n[i] * xd;
  }
  return r;
}

// plate rows at (xi, eta): curvature (3 x 12) and MITC4 shear (2 x 12).
struct PlateRows {
  Eigen::Matrix<double, 3, 12> kappa = Eigen::Matrix<double, 3, 12>::Zero();
  Eigen::Matrix<double, 2, 12> shear;
  double det_j = 0.0;
};

PlateRows PlateAt(const Frame& f, double xi, double eta) {
  PlateRows r;
  const Shape s = ShapeAt(xi, eta);
  const Eigen::Matrix2d j = Jacobian(s, f);
  r.det_j = j.determinant();
  const Eigen::Matrix<double, 2, 4> d = CartesianDerivatives(s, j);
  for (int i = 0; i < 4; ++i) {
    const int tx = 3 * i + 1, ty = 3 * i + 2;
    r.kappa(0, ty) = d(0, i);
    r.kappa(1, tx) = -d(1, i);
    r.kappa(2, ty) = d(1, i);
    r.kappa(2, tx) = -d(0, i);
  }
  // tying points A (0, 1), C (0, -1) for e_xi; D (1, 0), B (-1, 0) for e_eta.
  Eigen::Matrix<double, 2, 12> cov;
  cov.row(0) =
      0.5 * (1 + eta) * CovariantShear(f, 0, 1, 0) + 0.5 * (1 - eta) * CovariantShear(f, 0, -1, 0);
  cov.row(1) =
      0.5 * (1 + xi) * CovariantShear(f, 1, 0, 1) + 0.5 * (1 - xi) * CovariantShear(f, -1, 0, 1);
  r.shear = j.inverse() * cov;
  return r;
}

Matrix12 PlateStiffness(const Frame& f, const ShellProperties& p) {
  const double t = p.thickness_m;
  const Eigen::Matrix3d db = t * t * t / 12.0 * PlaneStress(p.E, p.nu);
  const double kgt = kShearCorrection * p.E / (2 * (1 + p.nu)) * t;
  Matrix12 k = Matrix12::Zero();
  for (double xi : {-kGaussPoint, kGaussPoint})
    for (double eta : {-kGaussPoint, kGaussPoint}) {
      const PlateRows r = PlateAt(f, xi, eta);
      k += r.det_j * (r.kappa.transpose() * db * r.kappa + kgt * r.shear.transpose() * r.shear);
    }
  return k;
}

// local DOF (0..23, order u v w theta_x theta_y theta_z per node) of membrane DOF m
// (u_i, v_i, theta_i) and plate DOF b (w_i, theta_x,i, theta_y,i).
constexpr int MembraneDof(int m) { return 6 * (m / 3) + std::array<int, 3>{0, 1, 5}[m % 3]; }
constexpr int PlateDof(int b) { return 6 * (b / 3) + 2 + b % 3; }

Matrix24 LocalMass(const Frame& f, const ShellProperties& p, MassKind kind) {
  const double t = p.thickness_m;
  const double rt = p.rho * t, rotary = rt * t * t / 12.0;  // kg/m^2, kg
  const double per_area[6] = {rt, rt, rt, rotary, rotary, rotary};
  Eigen::Matrix4d nn = Eigen::Matrix4d::Zero();  // int N_i N_j dA
  for (double xi : {-kGaussPoint, kGaussPoint})
    for (double eta : {-kGaussPoint, kGaussPoint}) {
      const Shape s = ShapeAt(xi, eta);
      nn += Jacobian(s, f).determinant() * s.n * s.n.transpose();
    }
  Matrix24 m = Matrix24::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double w = kind == MassKind::kLumped ? (i == j ? nn.row(i).sum() : 0.0) : nn(i, j);
      for (int d = 0; d < 6; ++d) m(6 * i + d, 6 * j + d) = w * per_area[d];
    }
  return m;
}

// global -> local map (24 x 24): local = T global, per node [R, -R skew(d); 0, R].
Matrix24 Transformation(const Frame& f) {
  Matrix24 t = Matrix24::Zero();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& d = f.offset[k];
    Eigen::Matrix3d skew;
    skew << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
    t.block<3, 3>(6 * k, 6 * k) = f.rotation;
    t.block<3, 3>(6 * k, 6 * k + 3) = -f.rotation * skew;
    t.block<3, 3>(6 * k + 3, 6 * k + 3) = f.rotation;
  }
  return t;
}

}  // namespace

ElementMatrices24 ShellMatrices(int id, const std::array<Eigen::Vector3d, 4>& x,
                                const ShellProperties& p, MassKind kind) {
  return ShellMatrices(id, x, p, kind, ShellOptions{});
}

ElementMatrices24 ShellMatrices(int id, const std::array<Eigen::Vector3d, 4>& x,
                                const ShellProperties& p, MassKind kind,
                                const ShellOptions& options) {
  CheckProperties(id, p, options);
  const Frame f = MakeFrame(id, x);
  const Matrix12 km = MembraneStiffness(f, p, options);
  const Matrix12 kb = PlateStiffness(f, p);
  Matrix24 k = Matrix24::Zero();
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      k(MembraneDof(r), MembraneDof(c)) += km(r, c);
      k(PlateDof(r), PlateDof(c)) += kb(r, c);
    }
  const Matrix24 t = Transformation(f);
  ElementMatrices24 out;
  // exact symmetry (round-off of the triple products)
  out.stiffness = t.transpose() * k * t;
  out.stiffness = (0.5 * (out.stiffness + out.stiffness.transpose())).eval();
  const Matrix24 ml = LocalMass(f, p, kind);
  if (kind == MassKind::kLumped) {
    // isotropic per node (the same inertia about all three axes), so it is the same in
    // global axes; kept exactly diagonal (no warp offsets on a lumped mass)
    out.mass = ml;
  } else {
    out.mass = t.transpose() * ml * t;
    out.mass = (0.5 * (out.mass + out.mass.transpose())).eval();
  }
  return out;
}

ShellResultants ShellCentreResultants(int id, const std::array<Eigen::Vector3d, 4>& x,
                                      const ShellProperties& p, const Vector24& u) {
  CheckProperties(id, p, ShellOptions{});
  const Frame f = MakeFrame(id, x);
  const Vector24 ul = Transformation(f) * u;
  Eigen::Matrix<double, 16, 1> um = Eigen::Matrix<double, 16, 1>::Zero();
  Eigen::Matrix<double, 12, 1> ub;
  for (int r = 0; r < 12; ++r) {
    um(r) = ul(MembraneDof(r));
    ub(r) = ul(PlateDof(r));
  }
  const MembraneRows m = MembraneAt(f, 0.0, 0.0);  // incompatible strains vanish here
  const PlateRows b = PlateAt(f, 0.0, 0.0);
  const double t = p.thickness_m, g = p.E / (2 * (1 + p.nu));
  ShellResultants out;
  out.frame = f.rotation;
  out.membrane_N_per_m = t * PlaneStress(p.E, p.nu) * (m.b * um);
  out.moment_N_m_per_m = t * t * t / 12.0 * PlaneStress(p.E, p.nu) * (b.kappa * ub);
  out.shear_N_per_m = kShearCorrection * g * t * (b.shear * ub);
  out.drilling_residual_rad = (m.drill * um)(0);
  return out;
}

}  // namespace rq::structure
