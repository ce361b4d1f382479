#include "verification/shell_checks.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/types.h"
#include "core/modal/modal_analysis.h"
#include "core/structure/assembly.h"
#include "core/structure/model.h"

namespace rq::verification {
namespace {

namespace st = structure;
using st::MassKind;
using st::Model;
using st::ShellOptions;
using st::ShellProperties;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using V3 = Eigen::Vector3d;

constexpr double kShear = 5.0 / 6.0;

Check MakeShellCheck(const std::string& name, const std::string& ref, double got, double want, double limit,
           const std::string& unit, bool absolute = false) {
  Check c;
  c.group = "shell";
  c.name = name;
  c.reference = ref;
  c.computed = got;
  c.expected = want;
  c.limit = limit;
  c.absolute = absolute;
  c.unit = unit;
  return c;
}

ShellProperties Steel(double t) { return {2.1e11, 0.3, 7850.0, t}; }
double Shear(const ShellProperties& p) { return p.E / (2 * (1 + p.nu)); }
double PlateD(const ShellProperties& p) {
  return p.E * std::pow(p.thickness_m, 3) / (12 * (1 - p.nu * p.nu));
}

// --- meshes ------------------------------------------------------------------------------

struct Mesh {
  std::vector<V3> x;                      // node positions, m
  std::vector<std::array<int, 4>> quads;  // node indices
};

// nx x ny quads on the unit square mapped by `at` (s, r in [0, 1]); node i + (nx + 1) j.
Mesh Grid(int nx, int ny, const std::function<V3(double, double)>& at) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.x.push_back(at(double(i) / nx, double(j) / ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = i + (nx + 1) * j;
      m.quads.push_back({n0, n0 + 1, n0 + nx + 2, n0 + nx + 1});
    }
  return m;
}

Model ToModel(const Mesh& mesh, const ShellProperties& p, MassKind kind) {
  Model m;
  st::Material mat;
  mat.id = 1;
  mat.youngs_modulus_Pa = p.E;
  mat.poisson_ratio = p.nu;
  mat.density_kg_per_m3 = p.rho;
  m.materials.push_back(mat);
  m.mass_kind = kind;
  for (std::size_t i = 0; i < mesh.x.size(); ++i) m.nodes.push_back({int(i), mesh.x[i]});
  for (std::size_t e = 0; e < mesh.quads.size(); ++e)
    m.shells.push_back({int(e), mesh.quads[e], 1, p.thickness_m});
  return m;
}

// omega^2 (n_modes) of the assembled model, through Assemble and SolveModes.
Vector OmegaSquared(const Model& model, int n_modes, double shift) {
  const st::AssembledStructure s = st::Assemble(model);
  modal::ModalOptions o;
  o.n_modes = n_modes;
  o.shift_rad2_per_s2 = shift;
  o.tolerance = 1e-12;
  o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
  return modal::SolveModes(s.stiffness, s.mass, o).omega_squared;
}

// dense K (6 n_nodes square), assembled from ShellMatrices directly.
Matrix DenseStiffness(const Mesh& mesh, const ShellProperties& p, const ShellOptions& o) {
  Matrix k = Matrix::Zero(6 * mesh.x.size(), 6 * mesh.x.size());
  for (std::size_t e = 0; e < mesh.quads.size(); ++e) {
    const auto& q = mesh.quads[e];
    const std::array<V3, 4> x = {mesh.x[q[0]], mesh.x[q[1]], mesh.x[q[2]], mesh.x[q[3]]};
    const st::Matrix24 ke = st::ShellMatrices(int(e), x, p, MassKind::kConsistent, o).stiffness;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) k.block<6, 6>(6 * q[a], 6 * q[b]) += ke.block<6, 6>(6 * a, 6 * b);
  }
  return k;
}

// K u = f (n) with u = u_known where known; returns u (n).
Vector SolvePrescribed(const Matrix& k, const Vector& f, const std::vector<bool>& known,
                       const Vector& u_known) {
  std::vector<int> free;
  for (int i = 0; i < int(known.size()); ++i)
    if (!known[i]) free.push_back(i);
  const int nf = int(free.size());
  const Vector r = f - k * u_known;  // u_known is zero on the free DOFs
  Matrix kff(nf, nf);
  Vector rhs(nf);
  for (int a = 0; a < nf; ++a) {
    rhs(a) = r(free[a]);
    for (int b = 0; b < nf; ++b) kff(a, b) = k(free[a], free[b]);
  }
  Vector u = u_known;
  const Vector uf = kff.ldlt().solve(rhs);
  for (int a = 0; a < nf; ++a) u(free[a]) = uf(a);
  return u;
}

// --- plates ------------------------------------------------------------------------------

double KirchhoffOmega(const ShellProperties& p, double a, int m, int n) {
  return kPi * kPi * (m * m + n * n) / (a * a) * std::sqrt(PlateD(p) / (p.rho * p.thickness_m));
}

// Mindlin (1951) simply supported (hard) plate, mode sin(m pi x / a) sin(n pi y / a):
// with k^2 = pi^2 (m^2 + n^2) / a^2, S = kappa G t, I = rho t^3 / 12 the flexural branch of
//   (S k^2 - rho t w^2)(D k^2 + S - I w^2) = S^2 k^2.
double MindlinOmega(const ShellProperties& p, double a, int m, int n) {
  const double k2 = kPi * kPi * (m * m + n * n) / (a * a), t = p.thickness_m;
  const double s = kShear * Shear(p) * t, inertia = p.rho * t * t * t / 12;
  const double d = PlateD(p), rt = p.rho * t;
  const double qa = rt * inertia, qb = s * k2 * inertia + rt * d * k2 + rt * s,
               qc = s * d * k2 * k2;
  return std::sqrt(2 * qc / (qb + std::sqrt(qb * qb - 4 * qa * qc)));
}

// the a x a plate on an n x n mesh, hard simply supported: w = 0 on the edges and the
// rotation about the edge normal (theta_x on x = 0, a; theta_y on y = 0, a) held; the
// membrane is held on the edges (ux = uy = 0) and free inside.
Model SimplySupportedPlate(int n, double a, const ShellProperties& p, MassKind kind) {
  Model m = ToModel(Grid(n, n, [a](double s, double r) { return V3(a * s, a * r, 0); }), p, kind);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool x_edge = i == 0 || i == n, y_edge = j == 0 || j == n;
      if (!x_edge && !y_edge) continue;
      st::Support s{i + (n + 1) * j, {}};
      s.fixed[st::kUx] = s.fixed[st::kUy] = s.fixed[st::kUz] = true;
      s.fixed[st::kRx] = x_edge;
      s.fixed[st::kRy] = y_edge;
      m.supports.push_back(s);
    }
  return m;
}

double Fundamental(int n, const ShellProperties& p, MassKind kind) {
  return std::sqrt(OmegaSquared(SimplySupportedPlate(n, 1.0, p, kind), 1, 0.0)(0));
}

}  // namespace

Checks ShellPlateFrequencyChecks() {
  Checks out;
  // the six lowest (m, n) in ascending Kirchhoff order (the pairs are degenerate)
  const std::array<std::array<int, 2>, 6> mn = {{{1, 1}, {1, 2}, {2, 1}, {2, 2}, {1, 3}, {3, 1}}};
  std::array<double, 2> fe_error{};  // fundamental vs Mindlin, a/t = 100 and 1000
  for (int r : {0, 1}) {
    const double ratio = r == 0 ? 100 : 1000;
    const ShellProperties p = Steel(1.0 / ratio);
    const Vector w2 = OmegaSquared(SimplySupportedPlate(40, 1.0, p, MassKind::kConsistent), 6, 0);
    fe_error[r] = std::sqrt(w2(0)) / MindlinOmega(p, 1.0, 1, 1) - 1;
    for (int i = 0; i < 6; ++i) {
      std::ostringstream name;
      name << "SS plate a/t = " << ratio << ", 40x40, mode " << i + 1 << " (m,n) = (" << mn[i][0]
           << "," << mn[i][1] << ")";
      // 1 %: the brief's accuracy target; the Mindlin-Kirchhoff gap is <= 0.2 % at a/t = 100
      out.push_back(MakeShellCheck(name.str(), "Kirchhoff closed form (Leissa 1969)", std::sqrt(w2(i)),
                         KirchhoffOmega(p, 1.0, mn[i][0], mn[i][1]), 0.01, "rad/s"));
    }
  }
  // against each plate's own Mindlin answer: a locking element's error grows with (a/t)^2
  // (a ratio ~100 here); MITC4's stays the O(h^2) bending error. 5 % allows the shear part
  // of that error, relatively O((t/h)^2) <= 0.16 at a/t = 100 times a small coefficient.
  out.push_back(MakeShellCheck("SS plate 40x40 fundamental: error vs Mindlin, a/t = 1000 over a/t = 100",
                     "no locking: same error", fe_error[1] / fe_error[0], 1.0, 0.05, "-"));
  return out;
}

Checks ShellConvergenceChecks() {
  Checks out;
  const ShellProperties p = Steel(0.01);
  const double exact = MindlinOmega(p, 1.0, 1, 1);
  const std::array<int, 3> meshes = {8, 16, 32};
  for (MassKind kind : {MassKind::kConsistent, MassKind::kLumped}) {
    const std::string mass = kind == MassKind::kConsistent ? "consistent" : "lumped";
    std::array<double, 3> w{}, e{};
    for (int k = 0; k < 3; ++k) {
      w[k] = Fundamental(meshes[k], p, kind);
      e[k] = std::abs(w[k] / exact - 1);
    }
    // bilinear elements: eigenvalue error e = C h^2 (1 + c h^2 + ...) (Strang & Fix 1973,
    // ch. 6), so the observed rate is 2 + (3 / (4 ln 2)) c h^2 + ...; in units of the mode,
    // (k h)^2 = 2 pi^2 / N^2 = 0.31 at N = 8: the band 0.2 allows |c| up to 0.6.
    for (int k = 1; k < 3; ++k) {
      std::ostringstream name;
      name << "SS plate a/t = 100 fundamental, " << mass << " mass: rate " << meshes[k - 1] << "->"
           << meshes[k];
      out.push_back(MakeShellCheck(name.str(), "h^2 (bilinear elements)", std::log2(e[k - 1] / e[k]), 2.0,
                         0.2, "-", true));
    }
    // the finest mesh's own error, C (k h)^2 with (k h)^2 = 2 pi^2 / 32^2 = 0.019: 2e-3
    // allows C up to 0.1
    out.push_back(MakeShellCheck("SS plate a/t = 100 fundamental, " + mass + " mass, 32x32",
                       "Mindlin closed form (Mindlin 1951)", w[2], exact, 2e-3, "rad/s"));
    // Richardson with order 2, the limit the sequence converges to: it leaves -B h^4 / 4 of
    // e = A h^2 + B h^4, i.e. c e_16 (k h_16)^2 / 4 = 8e-5 c; 1e-5 allows |c| <= 0.12, and
    // the 16->32 rate above (2 + 0.084 c) says c ~ 0.04.
    out.push_back(MakeShellCheck("Richardson limit 16/32, " + mass + " mass",
                       "Mindlin closed form (Mindlin 1951)", w[2] + (w[2] - w[1]) / 3, exact, 1e-5,
                       "rad/s"));
  }
  return out;
}

// --- patch tests ---------------------------------------------------------------------------
namespace {

// MacNeal & Harder (1985) Fig. 2: 0.24 x 0.12 rectangle, interior nodes 4..7, placed at
// c + rot (x, y, 0).
Mesh MacNealHarderPatch(const Eigen::Matrix3d& rot) {
  const double xy[8][2] = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                           {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
  Mesh m;
  for (const auto& p : xy) m.x.push_back(V3(0.3, -0.2, 0.5) + rot * V3(p[0], p[1], 0));
  m.quads = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
  return m;
}

// the exact fields in the patch plane (x, y): membrane
//   u = e (x + y/2) - w0 y,  v = e (y + x/2) + w0 x,  theta_z = w0 = 1/2 (v,x - u,y),
// bending (Kirchhoff, gamma = 0): w = k (x^2 + x y + y^2) / 2, theta_x = w,y, theta_y = -w,x;
// resultants N = t C (e, e, e), M = D_b (-k, -k, -k), Q = 0.
constexpr double kStrain = 1e-3, kSpin = 2e-3, kCurvature = 1e-3;  // -, rad, 1/m

Vector6 PatchField(double x, double y, bool membrane, bool bending) {
  Vector6 u = Vector6::Zero();
  if (membrane)
    u << kStrain * (x + y / 2) - kSpin * y, kStrain * (y + x / 2) + kSpin * x, 0, 0, 0, kSpin;
  if (bending)
    u.segment<3>(2) << kCurvature * (x * x + x * y + y * y) / 2, kCurvature * (y + x / 2),
        -kCurvature * (x + y / 2);
  return u;
}

V3 PatchN(const ShellProperties& p) {
  return p.thickness_m * kStrain * V3(p.E / (1 - p.nu), p.E / (1 - p.nu), Shear(p));
}
V3 PatchM(const ShellProperties& p) {
  return -kCurvature * PlateD(p) * V3(1 + p.nu, 1 + p.nu, 0.5 * (1 - p.nu));
}

struct PatchResult {
  double nodal_error = 0.0;  // max interior |u - exact| / max |exact|
  V3 n_worst, m_worst;       // N, M (patch axes) of the element furthest off
  double shear = 0.0;        // max |Q| at the centres, N/m
  double drill = 0.0;        // max |theta_z - 1/2 (v,x - u,y)| at the centres, rad
  double condition = 0.0;    // of K on the interior DOFs
};

// 2 x 2 tensor (xx, yy, xy) from the element frame to the patch axes rot e_x, rot e_y.
V3 ToPatch(const V3& t, const Eigen::Matrix3d& frame, const Eigen::Matrix3d& rot) {
  const Eigen::Matrix2d a = frame.topRows<2>() * rot.leftCols<2>();
  Eigen::Matrix2d tl;
  tl << t(0), t(2), t(2), t(1);
  const Eigen::Matrix2d tp = a.transpose() * tl * a;
  return V3(tp(0, 0), tp(1, 1), tp(0, 1));
}

PatchResult RunPatch(const Eigen::Matrix3d& rot, bool membrane, bool bending,
                     const ShellProperties& p) {
  const Mesh mesh = MacNealHarderPatch(rot);
  const int n = 6 * int(mesh.x.size());
  Vector exact(n);
  for (std::size_t i = 0; i < mesh.x.size(); ++i) {
    const V3 l = rot.transpose() * (mesh.x[i] - mesh.x[0]);
    const Vector6 u = PatchField(l.x(), l.y(), membrane, bending);
    exact.segment<3>(6 * i) = rot * u.head<3>();
    exact.segment<3>(6 * i + 3) = rot * u.tail<3>();
  }
  // boundary (corner) nodes 0..3 prescribed in all six DOFs, the interior solved
  std::vector<bool> known(n, false);
  std::fill(known.begin(), known.begin() + 24, true);
  Vector u_known = Vector::Zero(n);
  u_known.head(24) = exact.head(24);
  const Matrix k = DenseStiffness(mesh, p, {});
  const Vector u = SolvePrescribed(k, Vector::Zero(n), known, u_known);
  PatchResult r;
  const Vector lambda =
      Eigen::SelfAdjointEigenSolver<Matrix>(k.bottomRightCorner(n - 24, n - 24)).eigenvalues();
  r.condition = lambda(lambda.size() - 1) / lambda(0);
  r.nodal_error = (u - exact).tail(n - 24).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff();
  const V3 n_exact = membrane ? PatchN(p) : V3::Zero(), m_exact = bending ? PatchM(p) : V3::Zero();
  double worst_n = -1, worst_m = -1;
  for (std::size_t e = 0; e < mesh.quads.size(); ++e) {
    std::array<V3, 4> x;
    st::Vector24 ue;
    for (int c = 0; c < 4; ++c) {
      x[c] = mesh.x[mesh.quads[e][c]];
      ue.segment<6>(6 * c) = u.segment<6>(6 * mesh.quads[e][c]);
    }
    const st::ShellResultants s = st::ShellCentreResultants(int(e), x, p, ue);
    const V3 nn = ToPatch(s.membrane_N_per_m, s.frame, rot);
    const V3 mm = ToPatch(s.moment_N_m_per_m, s.frame, rot);
    if ((nn - n_exact).norm() > worst_n) worst_n = (nn - n_exact).norm(), r.n_worst = nn;
    if ((mm - m_exact).norm() > worst_m) worst_m = (mm - m_exact).norm(), r.m_worst = mm;
    r.shear = std::max(r.shear, s.shear_N_per_m.norm());  // |Q| is the same in any in-plane axes
    r.drill = std::max(r.drill, std::abs(s.drilling_residual_rad));
  }
  return r;
}

}  // namespace

Checks ShellPatchChecks() {
  Checks out;
  const ShellProperties p{1e6, 0.25, 1.0, 1e-3};  // MacNeal & Harder (1985) Fig. 2
  const Eigen::Matrix3d flat = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.9, V3(1, -2, 0.5).normalized()).matrix();
  struct Case {
    const char* name;
    Eigen::Matrix3d rot;
    bool membrane, bending;
  };
  const std::string ref = "MacNeal & Harder (1985) patch: exact linear/quadratic field";
  for (const Case& c : {Case{"membrane patch, in plane", flat, true, false},
                        Case{"bending patch, in plane", flat, false, true},
                        Case{"membrane + bending patch, rotated in 3D", tilted, true, true}}) {
    const PatchResult r = RunPatch(c.rot, c.membrane, c.bending, p);
    const std::string name = c.name;
    // exact in exact arithmetic; the interior solve is good to ~cond(K_ff) eps (Higham
    // 2002, §7.1; cond = 3.4e7 here, membrane E t against bending D / a^2), resultants
    // (differences over an element) to a few times that
    const double lim = 10 * r.condition * std::numeric_limits<double>::epsilon();
    out.push_back(MakeShellCheck(name + ": interior nodes, max |error| / max |u|", ref, r.nodal_error, 0, lim,
                       "-", true));
    const V3 ne = PatchN(p), me = PatchM(p);
    if (c.membrane) {
      out.push_back(MakeShellCheck(name + ": N_xx, worst element", ref, r.n_worst(0), ne(0), lim, "N/m"));
      out.push_back(MakeShellCheck(name + ": N_yy, worst element", ref, r.n_worst(1), ne(1), lim, "N/m"));
      out.push_back(MakeShellCheck(name + ": N_xy, worst element", ref, r.n_worst(2), ne(2), lim, "N/m"));
    }
    if (c.bending) {
      out.push_back(MakeShellCheck(name + ": M_xx, worst element", ref, r.m_worst(0), me(0), lim, "N m/m"));
      out.push_back(MakeShellCheck(name + ": M_xy, worst element", ref, r.m_worst(2), me(2), lim, "N m/m"));
      // gamma = w,x + theta_y = 0 exactly, a difference of terms of size k a, a = 0.24 m
      out.push_back(MakeShellCheck(name + ": max |gamma| / (k a), gamma = Q / (5/6 G t)", ref,
                         r.shear / (kShear * Shear(p) * p.thickness_m) / (kCurvature * 0.24), 0,
                         lim, "-", true));
    }
    out.push_back(MakeShellCheck(name + ": max |theta_z - (v,x - u,y)/2| / spin", ref, r.drill / kSpin, 0,
                       lim, "-", true));
  }
  return out;
}

// --- rigid-body modes and frame invariance -----------------------------------------------

Checks ShellRigidBodyChecks() {
  Checks out;
  const ShellProperties p = Steel(0.02);
  constexpr double kFreeShift = -1e2;  // rad^2/s^2, below the first elastic omega^2 ~ 1e5
  struct Case {
    const char* name;
    Mesh mesh;
  };
  const std::array<Case, 3> cases = {
      Case{"free flat distorted plate 4x4",
           Grid(4, 4,
                [](double s, double r) {
                  return V3(s + 0.05 * std::sin(kPi * s) * std::sin(2 * kPi * r),
                            r + 0.05 * std::sin(2 * kPi * s) * std::sin(kPi * r), 0);
                })},
      Case{"free cylindrical panel R = 1 m, 90 deg, 6x4 facets",
           Grid(6, 4,
                [](double s, double r) {
                  return V3(std::sin((s - 0.5) * kPi / 2), r, std::cos((s - 0.5) * kPi / 2));
                })},
      Case{"free hyperbolic paraboloid z = 0.1 x y, 4x4 warped (0.6 %) facets",
           Grid(4, 4, [](double s, double r) { return V3(s, r, 0.1 * (s - 0.5) * (r - 0.5)); })}};
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(1.1, V3(0.3, -0.5, 0.8).normalized()).matrix();
  for (const Case& c : cases) {
    const Vector w2 = OmegaSquared(ToModel(c.mesh, p, MassKind::kConsistent), 12, kFreeShift);
    // rigid-body modes come out as round-off, ~eps omega^2_max ~ 1e-16 x 1e10..1e12 (the
    // rotary-shear modes of these meshes), below 1e-8 of omega^2_7..12 ~ 1e5..1e6; an
    // elastic mode below 1e-6 of them would be a mechanism.
    int zero = 0;
    for (int i = 0; i < 12; ++i) zero += std::abs(w2(i)) <= 1e-6 * w2(11);
    const std::string name = c.name;
    out.push_back(MakeShellCheck(name + ": modes with |omega^2| <= 1e-6 omega^2_12", "rigid body: 6", zero,
                       6.0, 0.0, "modes", true));
    out.push_back(MakeShellCheck(name + ": max |omega^2_1..6| / omega^2_7", "rigid body: 0",
                       w2.head(6).cwiseAbs().maxCoeff() / w2(6), 0.0, 1e-6, "-", true));
    Mesh moved = c.mesh;
    for (V3& x : moved.x) x = rot * x + V3(5, -3, 2);
    const Vector w2r = OmegaSquared(ToModel(moved, p, MassKind::kConsistent), 12, kFreeShift);
    double worst = 0.0;
    for (int i = 6; i < 12; ++i) worst = std::max(worst, std::abs(std::sqrt(w2r(i) / w2(i)) - 1));
    // frequencies of a rigidly moved mesh are the same; round-off ~ eps omega^2_max /
    // omega^2_7 ~ 1e-16 x 1e6 plus the 1e-12 Ritz tolerance
    out.push_back(MakeShellCheck(name + ": modes 7-12 after a rigid 3D rotation, max |f'/f - 1|",
                       "invariance under rigid motion", worst, 0.0, 1e-8, "-", true));
  }
  return out;
}

// --- cantilevers -----------------------------------------------------------------------
namespace {

// MacNeal & Harder (1985) straight beam: L = 6, width 0.2, thickness 0.1, E = 1e7,
// nu = 0.3, n_el x 1 shells in the x-y plane, clamped (all DOFs) at x = 0.
constexpr double kBeamL = 6.0, kBeamW = 0.2, kBeamT = 0.1;
const ShellProperties kBeamProps{1e7, 0.3, 1.0, kBeamT};

}  // namespace

double ShellBeamTip(int n_el, int dof, double load, double couple, bool hold_rx,
                    const ShellOptions& o, BeamMesh shape) {
  Mesh mesh = Grid(n_el, 1, [](double s, double r) { return V3(kBeamL * s, kBeamW * r, 0); });
  // interior upper nodes shifted by +-width (45 deg element sides)
  for (int i = 1; i < n_el && shape != BeamMesh::kRectangles; ++i)
    mesh.x[n_el + 1 + i].x() += (shape == BeamMesh::kParallelograms || i % 2) ? kBeamW : -kBeamW;
  const int n = 6 * int(mesh.x.size()), lower = n_el, upper = 2 * n_el + 1;
  std::vector<bool> known(n, false);
  for (int d = 0; d < 6; ++d) known[d] = known[6 * (n_el + 1) + d] = true;
  for (std::size_t i = 0; i < mesh.x.size() && hold_rx; ++i) known[6 * i + st::kRx] = true;
  // the force split over the two tip nodes; the couple as -+F along x, F = couple / width
  Vector f = Vector::Zero(n);
  f(6 * lower + dof) += load / 2;
  f(6 * upper + dof) += load / 2;
  f(6 * lower + st::kUx) += couple / kBeamW;
  f(6 * upper + st::kUx) -= couple / kBeamW;
  const Vector u = SolvePrescribed(DenseStiffness(mesh, kBeamProps, o), f, known, Vector::Zero(n));
  return 0.5 * (u(6 * lower + dof) + u(6 * upper + dof));
}

Checks ShellCantileverChecks() {
  Checks out;
  const double e = kBeamProps.E, nu = kBeamProps.nu, g = Shear(kBeamProps), l = kBeamL;
  constexpr int kN = 6;
  const double trapezoid = 1 - 1.0 / (4 * kN * kN);
  const std::string mh = "MacNeal & Harder (1985) straight beam, 6x1";
  // in plane: I = t h^3 / 12 about z, A = t h
  const double i_in = kBeamT * std::pow(kBeamW, 3) / 12, area = kBeamT * kBeamW;
  // a tip couple is pure bending: Q4 + incompatible modes reproduce it exactly on rectangles
  out.push_back(MakeShellCheck("in-plane tip couple, Q4 + incompatible modes, tip v", mh,
                     ShellBeamTip(kN, st::kUy, 0, 1, false, {}), l * l / (2 * e * i_in), 1e-9,
                     "m"));
  // plain Q4: each element's bending mode carries parasitic shear, stiffness ratio
  //   k_Q4 / k = 1/(1 - nu^2) + (a/b)^2 / (2 (1 + nu)), a/b = element length / height = 5
  // (energy of u = u0 xi eta against the exact pure-bending field); gamma -> 0 so that
  // the drilling penalty, which cannot follow the Q4 rotation jump between elements,
  // adds nothing: its share is O(gamma / G) = 1e-6.
  const double ab = (l / kN) / kBeamW;
  const double q4_ratio = 1 / (1 / (1 - nu * nu) + ab * ab / (2 * (1 + nu)));
  out.push_back(MakeShellCheck("in-plane tip couple, plain Q4 (gamma = 1e-6 G), tip v",
                     "Q4 parasitic-shear closed form on rectangles",
                     ShellBeamTip(kN, st::kUy, 0, 1, false, {false, 1e-6}),
                     q4_ratio * l * l / (2 * e * i_in), 1e-5, "m"));
  // tip shear P = 1: Timoshenko beam P L^3 / (3 E I) + P L / (kappa G A) = 0.1081. as the
  // elements bend exactly under a constant moment (above), each follows its mid-length
  // moment: exact nodal rotations, deflection by the trapezoid rule on them, i.e. the
  // bending part times 1 - 1 / (4 N^2) (derived for the strip below). the limit is the
  // shear share P L / (kappa G A) of the tip deflection, which the fully clamped root
  // section (no warping) changes at most by O(1).
  const double bend_in = l * l * l / (3 * e * i_in), shear_in = l / (kShear * g * area);
  out.push_back(MakeShellCheck("in-plane tip shear, Q4 + incompatible modes, tip v",
                     "Timoshenko beam 0.1081 x (1 - 1/(4 N^2)) on the bending part",
                     ShellBeamTip(kN, st::kUy, 1, 0, false, {}), bend_in * trapezoid + shear_in,
                     shear_in / (bend_in + shear_in), "m"));
  // out of plane (P = 1 along z), free edges: narrow beam with E, 0.4321. limit: the
  // discrete 1/(4 N^2) plus the root element, whose anticlastic curvature the clamp holds
  // (plate stiffness D, 1/(1 - nu^2) stiffer), carrying 1 - (5/6)^3 = 42 % of the tip
  // flexibility int M^2 / EI: at most nu^2 x 0.42.
  const double i_out = kBeamW * std::pow(kBeamT, 3) / 12;
  out.push_back(MakeShellCheck("transverse tip shear, narrow strip (free edges), tip w", mh,
                     ShellBeamTip(kN, st::kUz, 1, 0, false, {}),
                     l * l * l / (3 * e * i_out) + shear_in,
                     1 - trapezoid + nu * nu * (1 - std::pow(1 - 1.0 / kN, 3)), "m"));
  // cylindrical bending (theta_x held: kappa_yy = 0): plate strip D = E t^3 / (12 (1 - nu^2))
  // per width. with w, theta_y uniform across the width MITC4 is the linear Timoshenko
  // element with mid-point shear: the element moment is the mid-length one, the nodal
  // rotations exact, the deflection the trapezoid rule on a parabola of rotation, short by
  // N a^3 P / (12 D b) = (P L^3 / (3 D b)) / (4 N^2); so tip w = P L^3 / (3 D b) (1 - 1 /
  // (4 N^2)) + P L / (kappa G t b) exactly, to round-off.
  const double d_b = kBeamW * e * std::pow(kBeamT, 3) / (12 * (1 - nu * nu));
  out.push_back(MakeShellCheck("plate strip in cylindrical bending, tip w",
                     "Timoshenko plate strip, 1 - 1/(4 N^2) of mid-point shear",
                     ShellBeamTip(kN, st::kUz, 1, 0, true, {}),
                     l * l * l / (3 * d_b) * trapezoid + shear_in, 1e-9, "m"));
  return out;
}

Checks ShellChecks() {
  Checks out;
  for (const auto& f : {ShellPatchChecks, ShellRigidBodyChecks, ShellCantileverChecks,
                        ShellPlateFrequencyChecks, ShellConvergenceChecks}) {
    const Checks c = f();
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

}  // namespace rq::verification
