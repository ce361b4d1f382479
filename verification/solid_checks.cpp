// verification/solid_checks.cpp: see solid_checks.h for what is checked against what.
#include "verification/solid_checks.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/types.h"
#include "core/modal/modal_analysis.h"
#include "core/structure/assembly.h"
#include "core/verify.h"

namespace rq::verification {
namespace {

namespace st = structure;

// local corner bits (x, y, z) of hexahedron node k, the node order of model.h Solid.
constexpr int kBits[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

int CornerIndex(int bx, int by, int bz) { return 4 * bz + (by ? 3 - bx : bx); }

struct HexMesh {
  std::vector<Eigen::Vector3d> x;       // node positions (n_nodes), m
  std::vector<std::array<int, 8>> hex;  // node indices of each element
  std::array<Eigen::Vector3d, 8> Corners(int e) const {
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; ++k) c[k] = x[hex[e][k]];
    return c;
  }
};

// MacNeal & Harder (1985) Fig. 3: nodes 0-7 the cube corners, 8-15 the interior nodes of
// their table (each near the corner of the same bits); one inner hexahedron and six that
// join a face of the cube to the matching face of the inner one.
HexMesh PatchMesh() {
  HexMesh m;
  for (const auto& b : kBits) m.x.emplace_back(b[0], b[1], b[2]);
  const double inner[8][3] = {{0.249, 0.342, 0.192}, {0.826, 0.288, 0.288}, {0.850, 0.649, 0.263},
                              {0.273, 0.750, 0.230}, {0.320, 0.186, 0.643}, {0.677, 0.305, 0.683},
                              {0.788, 0.693, 0.644}, {0.165, 0.745, 0.702}};
  for (const auto& p : inner) m.x.emplace_back(p[0], p[1], p[2]);
  m.hex.push_back({8, 9, 10, 11, 12, 13, 14, 15});
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      std::array<int, 8> h{};
      for (int k = 0; k < 8; ++k) {
        int b[3] = {kBits[k][0], kBits[k][1], kBits[k][2]};
        const bool outer = b[axis] == side;  // the local layer on the cube face
        b[axis] = side;
        h[k] = CornerIndex(b[0], b[1], b[2]) + (outer ? 0 : 8);
      }
      m.hex.push_back(h);
    }
  }
  return m;
}

// nx x ny x nz bricks on [0, L] x [-b/2, b/2] x [-h/2, h/2].
HexMesh BoxMesh(int nx, int ny, int nz, double l, double b, double h) {
  HexMesh m;
  auto node = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.x.emplace_back(l * i / nx, b * (double(j) / ny - 0.5), h * (double(k) / nz - 0.5));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::array<int, 8> e{};
        for (int c = 0; c < 8; ++c) e[c] = node(i + kBits[c][0], j + kBits[c][1], k + kBits[c][2]);
        m.hex.push_back(e);
      }
  return m;
}

// node ids = mesh indices, solid ids = element index + 1, one material.
st::Model ToModel(const HexMesh& mesh, const st::SolidProperties& p, st::MassKind kind) {
  st::Model model;
  st::Material mat;
  mat.id = 1;
  mat.youngs_modulus_Pa = p.E;
  mat.poisson_ratio = p.nu;
  mat.density_kg_per_m3 = p.rho;
  model.materials.push_back(mat);
  for (size_t i = 0; i < mesh.x.size(); ++i)
    model.AddNode(static_cast<int>(i), mesh.x[i][0], mesh.x[i][1], mesh.x[i][2]);
  for (size_t e = 0; e < mesh.hex.size(); ++e) {
    st::Solid s;
    s.id = static_cast<int>(e) + 1;
    s.nodes = mesh.hex[e];
    s.material = 1;
    model.solids.push_back(s);
  }
  model.mass_kind = kind;
  return model;
}

// K (3 n_nodes square) with node DOF (node, d) at dof_map[3 node + d] (empty: 3 node + d),
// assembled here so that the formulation can be varied (Assemble uses the default) and
// DOFs tied.
SparseMatrix LocalStiffness(const HexMesh& mesh, const st::SolidProperties& p,
                            const st::SolidFormulation& f, const std::vector<int>& dof_map = {}) {
  auto dof = [&](int node, int d) {
    return dof_map.empty() ? 3 * node + d : dof_map[3 * node + d];
  };
  Triplets t;
  for (size_t e = 0; e < mesh.hex.size(); ++e) {
    const st::Matrix24 k =
        st::SolidMatrices(static_cast<int>(e) + 1, mesh.Corners(e), p, st::MassKind::kConsistent, f)
            .stiffness;
    for (int a = 0; a < 24; ++a)
      for (int b = 0; b < 24; ++b)
        t.emplace_back(dof(mesh.hex[e][a / 3], a % 3), dof(mesh.hex[e][b / 3], b % 3), k(a, b));
  }
  const int n = 3 * static_cast<int>(mesh.x.size());
  SparseMatrix k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

// solves K u = f for the DOFs not prescribed, u = u_given on the prescribed ones; k (n x n),
// prescribed (n), u_given (n, zero where not prescribed), f (n). returns u (n). with P
// (n x n_free) selecting the free DOFs: P^T K P u_f = P^T (f - K u_given).
Vector SolvePrescribed(const SparseMatrix& k, const std::vector<bool>& prescribed,
                       const Vector& u_given, const Vector& f) {
  Triplets t;
  int n_free = 0;
  for (int i = 0; i < static_cast<int>(k.rows()); ++i)
    if (!prescribed[i]) t.emplace_back(i, n_free++, 1.0);
  SparseMatrix p(k.rows(), n_free);
  p.setFromTriplets(t.begin(), t.end());
  const SparseMatrix kff = p.transpose() * k * p;
  const Eigen::SimplicialLDLT<SparseMatrix> ldlt(kff);
  RQ_VERIFY(ldlt.info() == Eigen::Success, "solid check: K_ff is singular");
  return u_given + p * ldlt.solve(p.transpose() * (f - k * u_given));
}

// --- patch test ------------------------------------------------------------------------
const st::SolidProperties kPatchMaterial{1e6, 0.25, 1000.0};

Eigen::Vector3d PatchField(const Eigen::Vector3d& x) {
  return 1e-3 *
         Eigen::Vector3d(2 * x[0] + x[1] + x[2], x[0] + 2 * x[1] + x[2], x[0] + x[1] + 2 * x[2]) /
         2.0;
}

struct SolidPatchResult {
  double u_error = 0.0;          // max |u - u_exact| / max |u_exact| over interior nodes
  double worst_normal_Pa = 0.0;  // the normal stress farthest from 2000 Pa
  double worst_shear_Pa = 0.0;   // the shear stress farthest from 400 Pa
};

// k (3 n_nodes square, DOF 3 node + direction) of the patch mesh.
SolidPatchResult SolvePatch(const HexMesh& mesh, const SparseMatrix& k, const st::SolidFormulation& f) {
  const int n = 3 * static_cast<int>(mesh.x.size());
  std::vector<bool> prescribed(n, false);
  Vector u_given = Vector::Zero(n);
  for (int i = 0; i < 8; ++i)  // the cube corners carry the imposed field
    for (int d = 0; d < 3; ++d) {
      prescribed[3 * i + d] = true;
      u_given[3 * i + d] = PatchField(mesh.x[i])[d];
    }
  const Vector u = SolvePrescribed(k, prescribed, u_given, Vector::Zero(n));
  SolidPatchResult r;
  double u_max = 0.0;
  for (size_t i = 0; i < mesh.x.size(); ++i) u_max = std::max(u_max, PatchField(mesh.x[i]).norm());
  for (size_t i = 8; i < mesh.x.size(); ++i)
    r.u_error = std::max(r.u_error, (u.segment<3>(3 * i) - PatchField(mesh.x[i])).norm() / u_max);
  r.worst_normal_Pa = 2000.0;
  r.worst_shear_Pa = 400.0;
  auto worse = [](double& worst, double v, double exact) {
    if (std::abs(v - exact) > std::abs(worst - exact)) worst = v;
  };
  for (size_t e = 0; e < mesh.hex.size(); ++e) {
    Eigen::Matrix<double, 24, 1> ue;
    for (int a = 0; a < 8; ++a) ue.segment<3>(3 * a) = u.segment<3>(3 * mesh.hex[e][a]);
    for (const st::Stress6& s :
         st::SolidStresses(static_cast<int>(e) + 1, mesh.Corners(e), kPatchMaterial, ue, f))
      for (int c = 0; c < 3; ++c) {
        worse(r.worst_normal_Pa, s[c], 2000.0);
        worse(r.worst_shear_Pa, s[c + 3], 400.0);
      }
  }
  return r;
}

// --- cantilever ------------------------------------------------------------------------
constexpr double kBarL = 10.0, kBarB = 1.0, kBarH = 1.0;  // m
constexpr double kTipLoad_N = 1e6;
const st::SolidProperties kSteel{2.1e11, 0.0, 7850.0};
constexpr double kKappa = 5.0 / 6.0;  // Cowper (1966), rectangle, nu = 0

double ShearModulus(const st::SolidProperties& p) { return p.E / (2.0 * (1.0 + p.nu)); }

// lowest n_modes elastic modes of the bar on an nx x ny x nz mesh, clamped at x = 0 or
// free, told apart by symmetry: bending moves some cross-section sideways on average (the
// sum of uy or uz over its nodes), axial along the bar, torsion neither (uy, uz and the
// warping ux are antisymmetric in y and z). rigid-body modes are skipped.
SolidBarFrequencies SolveBar(int nx, int ny, int nz, st::MassKind kind, int n_modes, bool clamped) {
  const HexMesh mesh = BoxMesh(nx, ny, nz, kBarL, kBarB, kBarH);
  st::Model model = ToModel(mesh, kSteel, kind);
  if (clamped)
    for (size_t i = 0; i < mesh.x.size(); ++i)
      if (mesh.x[i][0] == 0.0) model.Fix(static_cast<int>(i), {st::kUx, st::kUy, st::kUz});
  const st::AssembledStructure s = st::Assemble(model);
  modal::ModalOptions o;
  o.n_modes = n_modes;
  o.shift_rad2_per_s2 = clamped ? 0.0 : -1e2;  // free: ~1e-3 of the lowest elastic omega^2
  o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
  SolidBarFrequencies out;
  for (int m = 0; m < modes.size(); ++m) {
    if (modes.omega_squared[m] < 1e-8 * modes.omega_squared[modes.size() - 1]) continue;
    std::vector<Eigen::Vector3d> mean(nx + 1, Eigen::Vector3d::Zero());  // per section
    double total = 0.0;
    for (size_t i = 0; i < mesh.x.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        const int q = s.Equation(static_cast<int>(i), d);
        if (q < 0) continue;
        mean[i % (nx + 1)][d] += modes.shapes(q, m);  // BoxMesh numbers x fastest
        total += std::abs(modes.shapes(q, m));
      }
    double sideways = 0.0, along = 0.0;
    for (const Eigen::Vector3d& v : mean) {
      sideways += std::abs(v[1]) + std::abs(v[2]);
      along += std::abs(v[0]);
    }
    const double w = modes.omega()[m];
    if (sideways > 1e-6 * total) {
      out.bending.push_back(w);
    } else {
      (along > 1e-6 * total ? out.axial : out.torsion).push_back(w);
    }
  }
  return out;
}

TimoshenkoBeam BarBeam() {
  const double a = kBarB * kBarH, i = kBarB * std::pow(kBarH, 3) / 12.0;
  return {kSteel.E * i, kKappa * ShearModulus(kSteel) * a, kSteel.rho * a, kSteel.rho * i, kBarL};
}

Check Relative(const std::string& name, const std::string& ref, double computed, double expected,
               double limit, const std::string& unit) {
  return {"solid", name, ref, computed, expected, limit, false, unit};
}

double At(const std::vector<double>& v, size_t i) { return i < v.size() ? v[i] : NAN; }

// 1 when building the model throws InputError whose message has all of `words`.
double ThrowsNaming(const st::Model& model, const std::vector<std::string>& words) {
  try {
    st::Assemble(model);
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& w : words)
      if (what.find(w) == std::string::npos) return 0.0;
    return 1.0;
  }
  return 0.0;
}

}  // namespace

std::vector<double> TimoshenkoCantileverOmegas(const TimoshenkoBeam& beam, int n) {
  const double b = beam.ei_N_m2, a = beam.kga_N, m = beam.rho_a_kg_per_m, j = beam.rho_i_kg_m,
               l = beam.length_m;
  // w = C1 cosh(al x) + C2 sinh(al x) + C3 cos(be x) + C4 sin(be x), with al^2, -be^2 the
  // roots S of  b S^2 + (b m / a + j) w^2 S + (j m w^4 / a - m w^2) = 0  and
  // psi = k_al (C1 sinh + C2 cosh) + k_be (C3 sin - C4 cos); the shear row is a (w' - psi).
  auto det = [&](double w) {
    const double w2 = w * w, bb = (b * m / a + j) * w2, cc = j * m * w2 * w2 / a - m * w2;
    const double root = std::sqrt(bb * bb - 4.0 * b * cc);
    const double al = std::sqrt((-bb + root) / (2.0 * b)), be = std::sqrt((bb + root) / (2.0 * b));
    const double ka = (al * al + m * w2 / a) / al, kb = (m * w2 / a - be * be) / be;
    const double ch = std::cosh(al * l), sh = std::sinh(al * l), c = std::cos(be * l),
                 s = std::sin(be * l);
    Eigen::Matrix4d d;
    d << 1, 0, 1, 0,                                           //
        0, ka, 0, -kb,                                         //
        ka * al * ch, ka * al * sh, kb * be * c, kb * be * s,  //
        -m * w2 / al * sh, -m * w2 / al * ch, -m * w2 / be * s, m * w2 / be * c;
    return d.determinant() / (ch * ch);
  };
  const double w_cut = j > 0.0 ? std::sqrt(a / j) : INFINITY;
  const double dw = 0.01 * 3.516 * std::sqrt(b / (m * std::pow(l, 4)));  // 1 % of EB mode 1
  std::vector<double> out;
  for (double lo = 5.0 * dw; static_cast<int>(out.size()) < n; lo += dw) {
    RQ_VERIFY(lo + dw < w_cut,
              "Timoshenko cantilever: mode " << out.size() + 1 << " above the shear cut-off");
    double x0 = lo, x1 = lo + dw;
    const bool neg0 = det(x0) < 0.0;
    if (neg0 == (det(x1) < 0.0)) continue;
    for (int it = 0; it < 100; ++it) {  // bisection
      const double xm = 0.5 * (x0 + x1);
      ((det(xm) < 0.0) == neg0 ? x0 : x1) = xm;
    }
    out.push_back(0.5 * (x0 + x1));
  }
  return out;
}

double SaintVenantTorsionConstant(double b_m, double h_m) {
  const double b = std::max(b_m, h_m), h = std::min(b_m, h_m);
  double sum = 0.0;
  for (int k = 1; k < 60; k += 2) sum += std::tanh(k * kPi * b / (2.0 * h)) / std::pow(k, 5);
  return b * h * h * h / 3.0 * (1.0 - 192.0 * h / (std::pow(kPi, 5) * b) * sum);
}

double SolidSectionTorsionConstant(int n) {
  // one layer of n x n cubes, thickness dx = 1 / n, in uniform twist theta: uy = -theta x z,
  // uz = theta x y at every node (the exact in-plane motion), ux (the warping) free but the
  // same on both faces (periodic), held at the centre node against the rigid slide.
  const double dx = 1.0 / n, theta = 1e-3;  // m, rad/m
  const HexMesh mesh = BoxMesh(1, n, n, dx, kBarB, kBarH);
  const int n_nodes = static_cast<int>(mesh.x.size());
  std::vector<int> map(3 * n_nodes);
  for (int i = 0; i < n_nodes; ++i) {
    const int twin = mesh.x[i][0] == 0.0 ? i : i - 1;  // BoxMesh: the x = dx node follows
    map[3 * i] = 3 * twin;
    map[3 * i + 1] = 3 * i + 1;
    map[3 * i + 2] = 3 * i + 2;
  }
  const int n_dof = 3 * n_nodes;  // the ux of the x = dx nodes stay unused
  const SparseMatrix k = LocalStiffness(mesh, kSteel, {}, map);
  std::vector<bool> prescribed(n_dof, false);
  Vector u_given = Vector::Zero(n_dof);
  for (int i = 0; i < n_nodes; ++i) {
    const Eigen::Vector3d& x = mesh.x[i];
    prescribed[3 * i + 1] = prescribed[3 * i + 2] = true;
    u_given[3 * i + 1] = -theta * x[0] * x[2];
    u_given[3 * i + 2] = theta * x[0] * x[1];
    if (x[0] > 0.0 || (x[1] == 0.0 && x[2] == 0.0)) prescribed[3 * i] = true;
  }
  const Vector u = SolvePrescribed(k, prescribed, u_given, Vector::Zero(n_dof));
  // strain energy u^T K u / 2 = G J theta^2 dx / 2.
  return u.dot(k * u) / (ShearModulus(kSteel) * theta * theta * dx);
}

SolidBarFrequencies SolidBarModes(int nx, int ny, int nz, bool clamped, int n_modes) {
  return SolveBar(nx, ny, nz, st::MassKind::kConsistent, n_modes, clamped);
}

double SolidPatchDisplacementError(const st::SolidFormulation& formulation) {
  const HexMesh mesh = PatchMesh();
  return SolvePatch(mesh, LocalStiffness(mesh, kPatchMaterial, formulation), formulation).u_error;
}

double SolidCantileverTipDeflection(int nx, int ny, int nz,
                                    const st::SolidFormulation& formulation) {
  const HexMesh mesh = BoxMesh(nx, ny, nz, kBarL, kBarB, kBarH);
  const int n = 3 * static_cast<int>(mesh.x.size());
  std::vector<bool> prescribed(n, false);
  Vector f = Vector::Zero(n);
  const double traction = kTipLoad_N / (kBarB * kBarH), quarter = kBarB * kBarH / (4.0 * ny * nz);
  for (int i = 0; i < n / 3; ++i) {
    if (mesh.x[i][0] == 0.0)
      for (int d = 0; d < 3; ++d) prescribed[3 * i + d] = true;
  }
  for (const auto& e : mesh.hex)  // the end face of an end element: its corners 1, 2, 5, 6
    for (int c : {1, 2, 5, 6})
      if (mesh.x[e[c]][0] == kBarL) f[3 * e[c] + 2] += traction * quarter;
  const Vector u =
      SolvePrescribed(LocalStiffness(mesh, kSteel, formulation), prescribed, Vector::Zero(n), f);
  return f.dot(u) / kTipLoad_N;
}

double SolidCantileverTimoshenkoDeflection() {
  const TimoshenkoBeam b = BarBeam();
  return kTipLoad_N * std::pow(kBarL, 3) / (3.0 * b.ei_N_m2) + kTipLoad_N * kBarL / b.kga_N;
}

Checks SolidPatchChecks() {
  const HexMesh mesh = PatchMesh();
  // through the library's own assembly, whose equations are here 3 node + direction (the
  // rotations nothing touches are dropped).
  const st::AssembledStructure s =
      st::Assemble(ToModel(mesh, kPatchMaterial, st::MassKind::kConsistent));
  for (int i = 0; i < static_cast<int>(mesh.x.size()); ++i)
    for (int d = 0; d < 3; ++d)
      RQ_VERIFY(s.Equation(i, d) == 3 * i + d,
                "patch: node " << i << " dof " << d << " at " << s.Equation(i, d));
  const SparseMatrix& k = s.stiffness;
  const SolidPatchResult r = SolvePatch(mesh, k, {});
  // the element reproduces a linear field exactly, so only round-off errs: K of 48 DOFs
  // with condition ~1e3 leaves ~1e-13 relative; 1e-10 is the brief's exactness.
  const std::string ref = "MacNeal & Harder (1985) Table 2 (exact linear field)";
  return {
      {"solid", "patch test: interior node displacement error / max |u|", ref, r.u_error, 0.0,
       1e-10, true, "-"},
      Relative("patch test: worst normal stress at the 56 Gauss points", ref, r.worst_normal_Pa,
               2000.0, 1e-10, "Pa"),
      Relative("patch test: worst shear stress at the 56 Gauss points", ref, r.worst_shear_Pa,
               400.0, 1e-10, "Pa"),
  };
}

Checks SolidCantileverChecks() {
  Checks c;
  // static: 20 x 4 x 4 bricks (0.5 x 0.25 x 0.25 m). beam theory's only uncertain part is
  // the shear term, 0.6 % of the total here; the clamped face (warping held) and the
  // uniform rather than parabolic end traction perturb it over a length ~h, a few % of it,
  // < 0.1 % of the total. the mesh error: the stress singularity at the clamp's edges
  // slows the static convergence (observed order ~1.5 over 5x1x1, 10x2x2, 20x4x4, printed
  // by the test), and the last step of that sequence puts 20x4x4 within ~0.15 % of its
  // limit. limit 0.5 %.
  c.push_back(Relative("cantilever 10x1x1 m, 20x4x4: tip deflection under end shear",
                       "Timoshenko beam, PL^3/3EI + PL/kGA, kappa 5/6",
                       SolidCantileverTipDeflection(20, 4, 4),
                       SolidCantileverTimoshenkoDeflection(), 5e-3, "m"));
  const SolidBarFrequencies modes = SolveBar(20, 4, 4, st::MassKind::kConsistent, 8, true);
  const std::vector<double> tim = TimoshenkoCantileverOmegas(BarBeam(), 2);
  // bending: Timoshenko (shear and rotary inertia change omega_1 by 0.5 %, omega_2 by 3 %
  // at L/h = 10, so Euler-Bernoulli would not do). the mesh error of a frequency is about
  // half the static one for mode 1 (< 0.1 %) and grows as (beta_n h)^2, x6.3 for mode 2;
  // Timoshenko theory's own error (kappa, the clamp) grows with (beta_n r)^2 as well.
  // limits 0.5 % and 1.5 %.
  c.push_back(Relative("cantilever 20x4x4: 1st bending frequency", "Timoshenko beam, clamped-free",
                       At(modes.bending, 0), tim[0], 5e-3, "rad/s"));
  c.push_back(Relative("cantilever 20x4x4: 2nd bending frequency", "Timoshenko beam, clamped-free",
                       At(modes.bending, 2), tim[1], 1.5e-2, "rad/s"));
  // axial: with nu = 0, u = sin(pi x / 2L) e_x is an exact 3D solution, omega = pi c / 2L.
  // linear elements of length h err by (k h)^2 / 24 = 2.6e-4 (k = pi / 2L, h = 0.5 m), up
  // with consistent and down with lumped mass. limit 1e-3.
  const double axial = kPi / (2.0 * kBarL) * std::sqrt(kSteel.E / kSteel.rho);
  c.push_back(Relative("cantilever 20x4x4: 1st axial frequency, consistent mass",
                       "rod, pi/(2L) sqrt(E/rho) (exact 3D for nu = 0)", At(modes.axial, 0), axial,
                       1e-3, "rad/s"));
  const SolidBarFrequencies lumped = SolveBar(20, 4, 4, st::MassKind::kLumped, 8, true);
  c.push_back(Relative("cantilever 20x4x4: 1st axial frequency, HRZ lumped mass",
                       "rod, pi/(2L) sqrt(E/rho) (exact 3D for nu = 0)", At(lumped.axial, 0), axial,
                       1e-3, "rad/s"));
  return c;
}

Checks SolidConvergenceChecks() {
  // the free bar: its 3D solution is smooth (the clamp's edges, where the stress is
  // singular and slows the static convergence, are absent), so the trilinear +
  // incompatible element shows its O(h^2) eigenvalue error (energy error O(h) squared).
  const SolidBarFrequencies m1 = SolveBar(5, 1, 1, st::MassKind::kConsistent, 12, false);
  const SolidBarFrequencies m2 = SolveBar(10, 2, 2, st::MassKind::kConsistent, 14, false);
  const SolidBarFrequencies m3 = SolveBar(20, 4, 4, st::MassKind::kConsistent, 14, false);
  // self-convergence, no reference needed: e = C h^p gives p = log2((w1 - w2) / (w2 - w3));
  // the next term (h^3 or h^4) still shows on the 5x1x1 mesh, so |p - 2| <= 0.3 (on
  // 10x2x2, 20x4x4, 40x8x8 p is 1.94, but that mesh is too slow for the suite).
  const double w1 = At(m1.bending, 0), w2 = At(m2.bending, 0), w3 = At(m3.bending, 0);
  const double p = std::log2((w1 - w2) / (w2 - w3));
  Checks c{{"solid",
            "free bar 10x1x1 m, 1st bending frequency: observed order, meshes 5x1x1, "
            "10x2x2, 20x4x4",
            "O(h^2) eigenvalue error of the trilinear + incompatible element", p, 2.0, 0.3, true,
            "-"}};
  // torsion: the section's Saint-Venant J from a twisted slice, sections 4x4, 8x8, 16x16.
  // the warping is smooth (the square's corners are convex and traction-free), so J errs
  // by O(h^2): observed order within 0.3 of 2, as above, and the Richardson value
  // J16 + (J16 - J8) / 3 is left with O(h^3), an order below J16's own error (~0.3 %):
  // limit 0.1 %.
  const double j4 = SolidSectionTorsionConstant(4), j8 = SolidSectionTorsionConstant(8),
               j16 = SolidSectionTorsionConstant(16);
  const double j = SaintVenantTorsionConstant(kBarB, kBarH);
  c.push_back({"solid", "twisted 1 x 1 m section: observed order of J, meshes 4x4, 8x8, 16x16",
               "O(h^2) energy error of the warping", std::log2((j4 - j8) / (j8 - j16)), 2.0, 0.3,
               true, "-"});
  c.push_back(Relative("twisted 1 x 1 m section: J, Richardson of 8x8 and 16x16",
                       "Saint-Venant series, J = 0.140577 a^4", j16 + (j16 - j8) / 3.0, j, 1e-3,
                       "m^4"));
  // the free bar's torsion mode on 20x4x4 is Saint-Venant's with the 4x4 section's J:
  // omega = (pi / L) sqrt(G J4 / rho I_p), up to the (k h)^2 / 24 = 1.0e-3 of the linear
  // elements along the bar (k = pi / L, h = 0.5 m) and the warping's own stiffness and
  // inertia (EGamma / GJ (pi / L)^2 ~ 1e-5). limit 3e-3.
  const double ip = kBarB * kBarH * (kBarB * kBarB + kBarH * kBarH) / 12.0;
  const double t3 = At(m3.torsion, 0);
  c.push_back(Relative("free bar 20x4x4: 1st torsion frequency",
                       "Saint-Venant, pi/L sqrt(G J / rho Ip), J of the 4x4 section", t3,
                       kPi / kBarL * std::sqrt(ShearModulus(kSteel) * j4 / (kSteel.rho * ip)), 3e-3,
                       "rad/s"));
  return c;
}

Checks SolidRigidBodyChecks() {
  Checks c;
  const HexMesh mesh = PatchMesh();
  const st::AssembledStructure s =
      st::Assemble(ToModel(mesh, kPatchMaterial, st::MassKind::kConsistent));
  modal::ModalOptions o;
  o.n_modes = 10;
  o.shift_rad2_per_s2 = -10.0;  // ~1e-3 of the lowest elastic omega^2 (~(pi c / 1 m)^2)
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
  int zero = 0;
  for (int i = 0; i < modes.size(); ++i)
    if (std::abs(modes.omega_squared[i]) < 1e-8 * modes.omega_squared[modes.size() - 1]) ++zero;
  // a free body has exactly the 6 rigid motions: round-off leaves |omega^2| ~ 1e-12 of the
  // elastic ones, a spurious (hourglass) mode would add a 7th.
  c.push_back({"solid", "free 7-element distorted patch: zero-frequency modes",
               "rigid-body motions of a free body", double(zero), 6.0, 0.0, true, "modes"});
  const Eigen::SelfAdjointEigenSolver<st::Matrix24> eig(
      st::SolidMatrices(1, mesh.Corners(0), kPatchMaterial, st::MassKind::kConsistent).stiffness);
  int null = 0;
  for (int i = 0; i < 24; ++i)
    if (eig.eigenvalues()[i] < 1e-10 * eig.eigenvalues()[23]) ++null;
  c.push_back({"solid", "distorted element: null space of K (24 x 24)",
               "rigid-body motions (rank 18)", double(null), 6.0, 0.0, true, "modes"});
  // the 7 elements tile the unit cube exactly (shared faces are the same bilinear
  // surfaces), so r^T M r = rho x 1 m^3 along each axis, to round-off.
  for (st::MassKind kind : {st::MassKind::kConsistent, st::MassKind::kLumped}) {
    const st::AssembledStructure sm = st::Assemble(ToModel(mesh, kPatchMaterial, kind));
    const Matrix r = sm.TranslationInfluence();
    double mx = 0.0;  // the largest of the three
    for (int d = 0; d < 3; ++d) mx = std::max(mx, r.col(d).dot(sm.mass * r.col(d)));
    c.push_back(Relative(kind == st::MassKind::kLumped ? "patch total mass, HRZ lumped"
                                                       : "patch total mass, consistent",
                         "rho x volume of the unit cube", mx, kPatchMaterial.rho, 1e-12, "kg"));
  }
  return c;
}

Checks SolidInputChecks() {
  Checks c;
  const HexMesh cube = BoxMesh(1, 1, 1, 1.0, 1.0, 1.0);
  auto one = [&](std::array<int, 8> nodes, double nu) {
    st::Model m = ToModel(cube, {2.1e11, nu, 7850.0}, st::MassKind::kConsistent);
    m.solids[0].id = 42;
    m.solids[0].nodes = nodes;
    return m;
  };
  const std::array<int, 8> h = cube.hex[0];
  const std::array<int, 8> inverted = {h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]};
  c.push_back({"solid", "inverted hexahedron (faces swapped): InputError naming it",
               "det J < 0 must be refused",
               ThrowsNaming(one(inverted, 0.3), {"solid 42", "Jacobian"}), 1.0, 0.0, true, "-"});
  st::Model flat = one(h, 0.3);
  for (st::Node& n : flat.nodes) n.x_m[2] = 0.0;
  c.push_back({"solid", "flattened hexahedron (zero volume): InputError naming it",
               "det J = 0 must be refused", ThrowsNaming(flat, {"solid 42", "Jacobian"}), 1.0, 0.0,
               true, "-"});
  c.push_back({"solid", "nu = 0.5: InputError naming the solid and the value",
               "D is singular at nu = 0.5", ThrowsNaming(one(h, 0.5), {"solid 42", "0.5"}), 1.0,
               0.0, true, "-"});
  return c;
}

Checks SolidChecks() {
  Checks all;
  for (const Checks& c : {SolidPatchChecks(), SolidCantileverChecks(), SolidConvergenceChecks(),
                          SolidRigidBodyChecks(), SolidInputChecks()})
    all.insert(all.end(), c.begin(), c.end());
  return all;
}

}  // namespace rq::verification
