#include "verification/rail_checks.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "core/modal/modal_analysis.h"
#include "core/modal/static_correction.h"
#include "core/structure/assembly.h"
#include "core/structure/line_foundation.h"
#include "core/structure/rail_line.h"
#include "core/structure/sections.h"
#include "core/verify.h"

namespace rq::verification {
namespace {

namespace st = rq::structure;
using Eigen::Vector3d;

// 60 kg rail (rail_checks.h)
constexpr double kRailE = 2.06e11, kRailNu = 0.3, kRailRho = 7850.0;
constexpr double kA = 7.75e-3, kIy = 3.09e-5, kIz = 5.12e-6, kJ = 2.0e-6;
constexpr double kRailG = kRailE / (2.0 * (1.0 + kRailNu));
constexpr double kRailEps = std::numeric_limits<double>::epsilon();

std::string Str(const char* a, double v, const char* b = "") {
  std::ostringstream os;
  os << a << v << b;
  return os.str();
}

Check MakeRailCheck(const std::string& name, const std::string& ref, double computed, double expected,
           double limit, bool absolute, const std::string& unit) {
  return Check{"rail", name, ref, computed, expected, limit, absolute, unit};
}

// materials 1 (rail steel), 2 (concrete); section 1 the rail (shear areas as given).
st::Model RailModel(double shear_area_m2 = 0.0) {
  st::Model m;
  m.materials.push_back({1, kRailE, std::nullopt, kRailNu, kRailRho});
  m.materials.push_back({2, 3.0e10, std::nullopt, 0.2, 2500.0});
  m.sections.push_back({1, kA, kIy, kIz, kJ, shear_area_m2, shear_area_m2});
  return m;
}

// a straight line of n_el elements from origin along dir; node ids first .. first + n_el.
void AddLine(st::Model& m, int id, int first, int n_el, double length, const Vector3d& origin,
             const Vector3d& dir, std::optional<st::LineFoundation> f, int section = 1,
             int material = 1) {
  st::RailLine r;
  r.id = id;
  r.name = id == 1 ? "rail" : "track";
  r.material = material;
  r.section = section;
  r.foundation = f;
  for (int k = 0; k <= n_el; ++k) {
    const Vector3d x = origin + dir.normalized() * (length * k / n_el);
    m.AddNode(first + k, x[0], x[1], x[2]);
    r.nodes.push_back(first + k);
  }
  m.rail_lines.push_back(r);
}

Vector Solve(const SparseMatrix& k, const Vector& f) {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(k);
  RQ_VERIFY(ldlt.info() == Eigen::Success, "rail checks: K could not be factored");
  return ldlt.solve(f);
}

// lambda_max / lambda_min of a (small) symmetric positive definite K.
double Condition(const SparseMatrix& k) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es{Matrix(k), Eigen::EigenvaluesOnly};
  return es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
}

// q (n_free) of the rigid motion u = a + theta x (x - o), rotations theta.
Vector RigidField(const st::Model& m, const st::AssembledStructure& s, const Vector3d& a,
                  const Vector3d& theta, const Vector3d& o) {
  Vector q(s.size());
  for (int eq = 0; eq < s.size(); ++eq) {
    const int node = s.full_dof[eq] / st::kDofsPerNode, d = s.full_dof[eq] % st::kDofsPerNode;
    const Vector3d u = a + theta.cross(m.nodes[node].x_m - o);
    q[eq] = d < 3 ? u[d] : theta[d - 3];
  }
  return q;
}

// hetényi (1946): an infinite beam on a Winkler foundation k under P at x = 0,
//   w(x) = P beta / (2k) e^{-beta|x|} (cos beta|x| + sin beta|x|),  beta = (k / 4EI)^{1/4}.
double Hetenyi(double p, double k, double ei, double x) {
  const double b = std::pow(k / (4.0 * ei), 0.25), bx = b * std::fabs(x);
  return p * b / (2.0 * k) * std::exp(-bx) * (std::cos(bx) + std::sin(bx));
}

// the tolerance of a Hermite-cubic mesh h on a line of length L against the infinite
// beam, relative to w(0): the cubic interpolation error h^4 / 384 max|w''''| with
// w'''' = -4 beta^4 w is (beta h)^4 / 96 of w(0); the FE deflection is within a small
// multiple of it (Galerkin best approximation), taken as 10; the free ends at L / 2
// change the deflection by the order of the field's decay there, e^{-beta L / 2}
// (taken twice).
double HetenyiTolerance(double k, double ei, double h, double length) {
  const double b = std::pow(k / (4.0 * ei), 0.25);
  return 10.0 * std::pow(b * h, 4) / 96.0 + 2.0 * std::exp(-b * length / 2.0);
}

constexpr double kOffsets[] = {0.0, 0.35, 0.85, -1.15, 1.55, 2.45, 3.95};

}  // namespace

Checks RailFoundationChecks() {
  Checks out;
  // --- vertical and lateral point loads: 30 m in 300 elements -----------------------
  const double length = 30.0, h = 0.1, p = 1.0e5, kv = 4.0e7, kl = 2.0e7;
  {
    st::LineFoundation f;
    f.vertical_N_per_m2 = kv;
    f.lateral_N_per_m2 = kl;
    f.roll_N_per_rad = 1.0e5;
    st::Model m = RailModel();
    AddLine(m, 1, 0, 300, length, Vector3d(-15, 0, 0), Vector3d::UnitX(), f);
    m.Fix(150, {st::kUx});  // the axial rigid motion: the foundation has no axial part
    const st::AssembledStructure s = st::Assemble(m);
    const st::RailLineMap map(m, s, 1);
    for (int plane = 0; plane < 2; ++plane) {
      const bool vertical = plane == 0;
      const double k = vertical ? kv : kl, ei = kRailE * (vertical ? kIy : kIz);
      const Vector3d load = vertical ? Vector3d(0, -p, 0) : Vector3d(p, 0, 0);
      const Vector u = Solve(s.stiffness, map.GeneralizedForce(15.0, 0, 0, load));
      const double w0 = Hetenyi(p, k, ei, 0.0), tol = HetenyiTolerance(k, ei, h, length);
      for (double x : kOffsets) {
        const double got = map.SectionDisplacement(u, 15.0 + x, 0, 0)[vertical ? 1 : 0];
        out.push_back(MakeRailCheck(Str(vertical ? "vertical point load, deflection at x = "
                                        : "lateral point load, deflection at x = ",
                               x, " m"),
                           "Hetényi (1946) infinite beam on a Winkler foundation",
                           (vertical ? -1e3 : 1e3) * got, 1e3 * Hetenyi(p, k, ei, x),
                           1e3 * tol * w0, true, "mm"));
      }
    }
  }
  // --- roll: uniform torque m on 10 m clamped in roll at s = 0 --------------------------
  //   GJ theta'' - k theta = -m, theta(0) = 0, theta'(L) = 0:
  //   theta = m / k (1 - cosh(lambda (L - x)) / cosh(lambda L)),  lambda = sqrt(k / GJ).
  // linear twist elements: nodal and interpolation errors O((lambda h)^2); the
  // interpolation bound h^2 / 8 max|theta''| = (lambda h)^2 / 8 m / k, the FE twist
  // within 8 times it: limit (lambda h)^2 m / k; and the observed order log2(e_h/e_h/2)
  // of the largest nodal error must be 2 (next term (lambda h)^2 ~ 3 % of it: +-0.1).
  {
    const double kr = 1.0e5, torque = 1.0e3, len = 10.0;
    const double lambda = std::sqrt(kr / (kRailG * kJ));
    const auto exact = [&](double x) {
      return torque / kr * (1.0 - std::cosh(lambda * (len - x)) / std::cosh(lambda * len));
    };
    double nodal_error[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const int n_el = level == 0 ? 50 : 100;
      st::LineFoundation f;
      f.vertical_N_per_m2 = f.lateral_N_per_m2 = kv;
      f.roll_N_per_rad = kr;
      st::Model m = RailModel();
      AddLine(m, 1, 0, n_el, len, Vector3d::Zero(), Vector3d::UnitX(), f);
      m.Fix(0, {st::kUx, st::kRx});
      const st::AssembledStructure s = st::Assemble(m);
      const st::RailLineMap map(m, s, 1);
      // the consistent load of the uniform torque: A^T (0, 0, m) by 2-point Gauss per
      // element (exact for the linear twist)
      Vector load = Vector::Zero(s.size());
      const double hh = len / n_el, g = 0.5 / std::sqrt(3.0);
      for (int e = 0; e < n_el; ++e)
        for (double xi : {0.5 - g, 0.5 + g})
          load += 0.5 * hh * map.GeneralizedForce((e + xi) * hh, 0, 0, Vector3d(0, 0, torque));
      const Vector u = Solve(s.stiffness, load);
      for (int k = 0; k <= n_el; ++k)
        nodal_error[level] =
            std::max(nodal_error[level],
                     std::fabs(map.SectionDisplacement(u, k * hh, 0, 0)[2] - exact(k * hh)));
      if (level == 1)
        for (double x : {0.37, 1.23, 2.5, 5.0, 10.0})
          out.push_back(MakeRailCheck(Str("uniform torque, roll at s = ", x, " m"),
                             "torsion member on a rotational foundation, closed form",
                             1e3 * map.SectionDisplacement(u, x, 0, 0)[2], 1e3 * exact(x),
                             1e3 * std::pow(lambda * hh, 2) * torque / kr, true, "mrad"));
    }
    out.push_back(MakeRailCheck("uniform torque, observed order of the roll (h = 0.2, 0.1 m)",
                       "linear elements: order 2", std::log2(nodal_error[0] / nodal_error[1]), 2.0,
                       0.1, true, ""));
  }
  // --- the Euler-Bernoulli element matrix: Cook et al. (2002) k L / 420 [...] --------
  {
    const double l = 0.6, k[3] = {2e7, 4e7, 1e5}, c[3] = {3e4, 5e4, 7e1};
    st::LineFoundation f{k[0], k[1], k[2], c[0], c[1], c[2], std::nullopt};
    st::Model m = RailModel();
    AddLine(m, 1, 0, 1, l, Vector3d::Zero(), Vector3d::UnitX(), f);
    const std::unordered_map<int, int> index = {{0, 0}, {1, 1}};
    Triplets kt, ct;
    st::AddLineFoundation(m, 0, index, kt, ct);
    double worst = 0.0;
    for (int which = 0; which < 2; ++which) {
      const double* v = which == 0 ? k : c;
      SparseMatrix got(12, 12);
      got.setFromTriplets(which == 0 ? kt.begin() : ct.begin(), which == 0 ? kt.end() : ct.end());
      Eigen::Matrix4d hermite;
      hermite << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l,  //
          54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l;
      Matrix want = Matrix::Zero(12, 12);
      const int lat[4] = {1, 5, 7, 11}, ver[4] = {2, 4, 8, 10};
      const double sign[4] = {1, -1, 1, -1};  // theta_y = -dw/dx
      for (int r = 0; r < 4; ++r)
        for (int q = 0; q < 4; ++q) {
          want(lat[r], lat[q]) = v[0] * l / 420 * hermite(r, q);
          want(ver[r], ver[q]) = v[1] * l / 420 * hermite(r, q) * sign[r] * sign[q];
        }
      want(3, 3) = want(9, 9) = v[2] * l / 3;
      want(3, 9) = want(9, 3) = v[2] * l / 6;
      // per entry, relative to its own block's largest entry (units differ by block)
      const Matrix diff = Matrix(got) - want;
      for (int r = 0; r < 12; ++r)
        for (int q = 0; q < 12; ++q) {
          const bool roll = (r == 3 || r == 9) && (q == 3 || q == 9);
          const bool latv = (r % 6 == 1 || r % 6 == 5) && (q % 6 == 1 || q % 6 == 5);
          const double scale = roll ? v[2] * l / 3 : (latv ? v[0] : v[1]) * l * 156 / 420;
          worst = std::max(worst, std::fabs(diff(r, q)) / scale);
        }
    }
    // 4-point Gauss sums of products: a few ulp of the block's largest entry
    out.push_back(MakeRailCheck("foundation element matrices K, C (Euler-Bernoulli, ground)",
                       "Cook et al. (2002) consistent foundation k L/420 [156 22L 54 -13L ...]",
                       worst, 0.0, 1e-14, true, "relative"));
  }
  return out;
}

// --- (b) the cross-section map ------------------------------------------------------------
// a cantilever line (5 m, 10 elements, along a skew direction) clamped at s = 0 under a
// tip section load (F_lat, F_vert, M_roll) at (y0, z0): in the line's axes
//   v = F_lat (x^2 (3L - x) / (6 E Iz) + x / (G As_y)),  w = F_vert (... Iy, As_z),
//   theta = (M_roll - z0 F_lat + y0 F_vert) x / (G J),
// and eq. (1) at any (s, y, z). the elements interpolate these exactly (cubic, the exact
// static Timoshenko functions, linear twist), so two errors remain:
// - the map alone, fed the exact nodal values: sums of <= 14 products of O(1) shape
//   values, ~30 ulp of the largest nodal value; limit 1e-13 of it;
// - through the solve K u = f: LDLT is backward stable, the forward error at most
//   n kappa(K) eps of |u| (n = 60 unknowns, kappa printed), times |A| ~ 1.
Checks RailMapChecks() {
  Checks out;
  const Vector3d dir = Vector3d(1.0, 0.5, 0.2).normalized(), origin(1, 2, 3);
  const double len = 5.0, fl = 2e4, fv = -8e4, mr = 1e3, y0 = 0.02, z0 = 0.09;
  const double points[5][3] = {
      {0.37, 0, 0}, {1.234, 0.03, -0.05}, {2.71, -0.02, 0.1}, {4.44, 0, 0.08}, {5.0, 0.02, 0.09}};
  for (int timo = 0; timo < 2; ++timo) {
    const double as = timo ? 0.5 * kA : 0.0;  // Timoshenko: kappa A = A / 2 assumed
    st::Model m = RailModel(as);
    AddLine(m, 1, 0, 10, len, origin, dir, std::nullopt);
    m.FixAll(0);
    const st::AssembledStructure s = st::Assemble(m);
    const st::RailLineMap map(m, s, 1);
    const double shear = timo ? 1.0 / (kRailG * as) : 0.0;
    const auto exact = [&](double x, double y, double z) {
      const double v = fl * (x * x * (3 * len - x) / (6 * kRailE * kIz) + x * shear);
      const double w = fv * (x * x * (3 * len - x) / (6 * kRailE * kIy) + x * shear);
      const double th = (mr - z0 * fl + y0 * fv) * x / (kRailG * kJ);
      return Vector3d(v - z * th, w + y * th, th);
    };
    // exact nodal values in global axes: v' or the Timoshenko section rotation
    // psi = v' - F / (G As), w likewise with theta_y = -(w' - F / (G As))
    Vector exact_q = Vector::Zero(s.size());
    const Eigen::Matrix3d r = map.Axes(0.0);
    for (int k = 1; k <= 10; ++k) {
      const double x = len * k / 10;
      const Vector3d sec = exact(x, 0, 0);
      const double dv = fl * (x * (2 * len - x) / (2 * kRailE * kIz)),
                   dw = fv * (x * (2 * len - x) / (2 * kRailE * kIy));
      const Vector3d u_loc(0.0, sec[0], sec[1]), th_loc(sec[2], -dw, dv);
      const Vector3d u = r.transpose() * u_loc, th = r.transpose() * th_loc;
      for (int d = 0; d < 3; ++d) {
        exact_q[s.Equation(k, d)] = u[d];
        exact_q[s.Equation(k, 3 + d)] = th[d];
      }
    }
    const Vector u = Solve(s.stiffness, map.GeneralizedForce(len, y0, z0, Vector3d(fl, fv, mr)));
    const double kappa = Condition(s.stiffness);
    const double solve_limit = s.size() * kappa * kRailEps * u.norm();
    const char* kind = timo ? "Timoshenko" : "Euler-Bernoulli";
    double map_err = 0, solve_err = 0, scale = exact_q.cwiseAbs().maxCoeff();
    for (const auto& pt : points) {
      const Vector3d want = exact(pt[0], pt[1], pt[2]);
      map_err = std::max(
          map_err,
          (map.SectionDisplacement(exact_q, pt[0], pt[1], pt[2]) - want).cwiseAbs().maxCoeff());
      solve_err =
          std::max(solve_err,
                   (map.SectionDisplacement(u, pt[0], pt[1], pt[2]) - want).cwiseAbs().maxCoeff());
    }
    out.push_back(MakeRailCheck(std::string("cantilever map between nodes, exact nodal values, ") + kind,
                       "closed-form cantilever: cubic bending + shear, linear twist", map_err, 0.0,
                       1e-13 * scale, true, "m"));
    out.push_back(
        MakeRailCheck(Str("cantilever solved, section motion at 5 points, kappa(K) = ", kappa) + ", " + kind,
             "closed-form cantilever: cubic bending + shear, linear twist", solve_err, 0.0,
             solve_limit, true, "m"));
  }
  // rigid motions, small rotations: u = a + theta x (p - o) at the section point p, so
  // (lateral, vertical, roll) = (y . u, z . u, x . theta); the cubic reproduces the
  // linear fields exactly: limit 1e-13 of the largest nodal value (~500 ulp)
  const Vector3d a(1e-3, -2e-3, 5e-4), theta(2e-4, -1e-4, 3e-4), o(0.5, -0.3, 0.2);
  for (int slaves = 0; slaves < 2; ++slaves) {
    st::Model m = RailModel();
    AddLine(m, 1, 0, 10, len, origin, dir, std::nullopt);
    Vector3d center = o;
    if (slaves) {  // every line node a slave of one master off the line
      center = Vector3d(2, -1, 0.5);
      m.AddNode(100, center[0], center[1], center[2]);
      for (int k = 0; k <= 10; ++k) m.rigid_links.push_back({k + 1, 100, k});
    }
    const st::AssembledStructure s = st::Assemble(m);
    const st::RailLineMap map(m, s, 1);
    const Vector q = RigidField(m, s, a, theta, center);
    double err = 0;
    for (const auto& pt : points) {
      const Eigen::Matrix3d r = map.Axes(pt[0]);
      const Vector3d u = a + theta.cross(map.Position(pt[0], pt[1], pt[2]) - center);
      const Vector3d want(r.row(1).dot(u), r.row(2).dot(u), r.row(0).dot(theta));
      err = std::max(
          err, (map.SectionDisplacement(q, pt[0], pt[1], pt[2]) - want).cwiseAbs().maxCoeff());
    }
    out.push_back(MakeRailCheck(slaves ? "rigid motion of a line of rigid-link slaves, 5 section points"
                              : "rigid motion of a free line, 5 section points",
                       "rigid-body kinematics u = a + theta x r", err, 0.0,
                       1e-13 * q.cwiseAbs().maxCoeff(), true, "m"));
  }
  return out;
}

// --- (c) a rail on a track line ---------------------------------------------------------
// rail a (z = 0.2 m) and track b (z = 0) equal, 30 m in 300 elements, tied by a vertical
// foundation k; -P on a and +P on b at midlength. with w up and d = w_a - w_b:
//   EI w_a^(4) + k d = -P delta,  EI w_b^(4) - k d = P delta  =>  EI d^(4) + 2k d = -2P delta,
// Hetényi with 2k and 2P: d = -2 w_Hetényi(P, 2k), and w_a + w_b = 0. ux, uy, rx, rz are
// zero in that solution and held; the common vertical motion is held by uz at b's two
// end nodes, where d is e^{-beta' L/2} of d(0) (inside HetenyiTolerance). then a rail on
// a held track (every track DOF fixed) must equal the rail on a ground foundation: the
// same matrices by two routes, to round-off (1e-12).
Checks RailOnTrackChecks() {
  Checks out;
  const double k = 4.0e7, p = 1.0e5, len = 30.0, h = 0.1, ei = kRailE * kIy;
  st::LineFoundation f;
  f.vertical_N_per_m2 = k;
  f.to_line = 2;
  for (int held = 0; held < 2; ++held) {
    st::Model m = RailModel();
    AddLine(m, 1, 0, 300, len, Vector3d(-15, 0, 0.2), Vector3d::UnitX(), f);
    AddLine(m, 2, 1000, 300, len, Vector3d(-15, 0, 0), Vector3d::UnitX(), std::nullopt);
    for (int i = 0; i <= 300; ++i) {
      m.Fix(i, {st::kUx, st::kUy, st::kRx, st::kRz});
      if (held) {
        m.FixAll(1000 + i);
      } else {
        m.Fix(1000 + i, {st::kUx, st::kUy, st::kRx, st::kRz});
      }
    }
    if (!held) {
      m.Fix(1000, {st::kUz});
      m.Fix(1300, {st::kUz});
    }
    const st::AssembledStructure s = st::Assemble(m);
    const st::RailLineMap ra(m, s, 1), tb(m, s, 2);
    Vector load = ra.GeneralizedForce(15.0, 0, 0, Vector3d(0, -p, 0));
    if (!held) load += tb.GeneralizedForce(15.0, 0, 0, Vector3d(0, p, 0));
    const Vector u = Solve(s.stiffness, load);
    if (!held) {
      const double d0 = 2.0 * Hetenyi(p, 2 * k, ei, 0.0);
      const double tol = HetenyiTolerance(2 * k, ei, h, len);
      for (double x : {0.0, 0.35, 0.85, 1.55, 2.45}) {
        // b's section point under a's node axis: (y, z) = (0, 0.2)
        const double d = ra.SectionDisplacement(u, 15 + x, 0, 0)[1] -
                         tb.SectionDisplacement(u, 15 + x, 0, 0.2)[1];
        out.push_back(MakeRailCheck(Str("rail on track, relative deflection at x = ", x, " m"),
                           "Hetényi (1946) with 2k: EI d^(4) + 2k d = -2P delta", 1e3 * d,
                           -2e3 * Hetenyi(p, 2 * k, ei, x), 1e3 * tol * d0, true, "mm"));
      }
      const double sum =
          ra.SectionDisplacement(u, 15, 0, 0)[1] + tb.SectionDisplacement(u, 15, 0, 0)[1];
      out.push_back(MakeRailCheck("rail on track, w_a + w_b at the load", "antisymmetry", 1e3 * sum, 0.0,
                         1e3 * tol * d0, true, "mm"));
      continue;
    }
    st::Model g = RailModel();
    st::LineFoundation fg = f;
    fg.to_line.reset();
    AddLine(g, 1, 0, 300, len, Vector3d(-15, 0, 0.2), Vector3d::UnitX(), fg);
    for (int i = 0; i <= 300; ++i) g.Fix(i, {st::kUx, st::kUy, st::kRx, st::kRz});
    const st::AssembledStructure sg = st::Assemble(g);
    const st::RailLineMap rg(g, sg, 1);
    const Vector ug = Solve(sg.stiffness, rg.GeneralizedForce(15.0, 0, 0, Vector3d(0, -p, 0)));
    for (double x : {0.0, 0.85})
      out.push_back(MakeRailCheck(Str("rail on a held track vs on the ground, deflection at x = ", x, " m"),
                         "the same foundation by two routes",
                         1e3 * ra.SectionDisplacement(u, 15 + x, 0, 0)[1],
                         1e3 * rg.SectionDisplacement(ug, 15 + x, 0, 0)[1], 1e-12, false, "mm"));
  }
  return out;
}

// --- (d) the static correction of a rail on pads ----------------------------------------
// a 12 m rail (nodes every 0.3 m) on pads every 0.6 m: node springs (uz 60 MN/m, uy
// 30 MN/m, ux 20 MN/m, rx 100 kN m/rad) to pad nodes rigid-linked to a concrete girder
// 1 m below (2 m wide, 1 m deep, pinned at both ends). a wheel load (20 kN lateral,
// -80 kN vertical) on the head (y, z) = (0, 0.09) m at s = 6.15 m, between pads and
// nodes; observed: the vertical deflection there, a = row 2 of A(s, y, z).
// the independent answer is the full dense spectrum (Eigen's dense generalized solver,
// not Spectra): a^T u_red(n) = sum_{i<=n} (a.phi_i)(phi_i.f) / omega_i^2 and a^T K^-1 f
// the sum over all modes, so error_without(n) = |tail sum| / |total|. the dense
// solver's round-off is eps of the largest omega^2 in each term, up to kappa_w eps of the
// total (kappa_w = omega_max^2 / omega_1^2): limit 10 kappa_w eps on the ratio. with the
// correction only two roundings per component remain:
// limit 4 eps sum_i |a_i| max(|u_red,i|, |u_full,i|) / |a^T u_full|. the full LDLT solve
// against a dense Cholesky one: forward error n kappa(K) eps.
Checks StaticCorrectionChecks() {
  Checks out;
  st::Model m = RailModel();
  m.sections.push_back(st::RectangleSection(2, 2.0, 1.0));
  AddLine(m, 1, 1, 40, 12.0, Vector3d::Zero(), Vector3d::UnitX(), std::nullopt);
  const int dofs[4] = {st::kUz, st::kUy, st::kUx, st::kRx};
  const double ks[4] = {6e7, 3e7, 2e7, 1e5};
  for (int i = 0; i <= 20; ++i) {
    m.AddNode(101 + i, 0.6 * i, 0, -1.0);
    m.AddNode(201 + i, 0.6 * i, 0, 0.0);
    if (i < 20) m.beams.push_back({i + 1, 101 + i, 102 + i, 2, 2, Vector3d::UnitY()});
    m.rigid_links.push_back({i + 1, 101 + i, 201 + i});
    for (int d = 0; d < 4; ++d)
      m.node_springs.push_back({4 * i + d + 1, 1 + 2 * i, 201 + i, dofs[d], ks[d], 0.0});
  }
  m.Fix(101, {st::kUx, st::kUy, st::kUz, st::kRx});
  m.Fix(121, {st::kUy, st::kUz, st::kRx});
  const st::AssembledStructure s = st::Assemble(m);
  const st::RailLineMap map(m, s, 1);
  const double at = 6.15, yh = 0.0, zh = 0.09;
  const Vector f = map.GeneralizedForce(at, yh, zh, Vector3d(2e4, -8e4, 0));
  const Vector a = Matrix(map.Map(at, yh, zh)).row(1).transpose();

  modal::ModalOptions o;
  o.n_modes = 80;
  const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> dense(Matrix(s.stiffness), Matrix(s.mass));
  const Vector w2 = dense.eigenvalues();
  const Vector ta = dense.eigenvectors().transpose() * a;
  const Vector tf = dense.eigenvectors().transpose() * f;
  const Vector terms = ta.cwiseProduct(tf).cwiseQuotient(w2);
  const double total = terms.sum(), kappa_w = w2.maxCoeff() / w2.minCoeff();
  const double kappa = Condition(s.stiffness);
  for (int n : {5, 10, 20, 40, 80}) {
    modal::Modes kept;
    kept.omega_squared = modes.omega_squared.head(n);
    kept.shapes = modes.shapes.leftCols(n);
    const modal::StaticCorrection corr(s.stiffness, kept);
    const modal::StaticCorrectionReport r = modal::ReportStaticCorrection(corr, f, a);
    const double tail = std::fabs(terms.tail(terms.size() - n).sum()) / std::fabs(total);
    out.push_back(MakeRailCheck(Str("rail on pads: error of the reduced deflection, n = ", n, " modes"),
                       "tail of the full dense spectrum (Eigen dense generalized solver)",
                       r.error_without, tail, 10 * kappa_w * kRailEps, true, ""));
    double bound = 0;
    for (int i = 0; i < a.size(); ++i)
      bound +=
          std::fabs(a[i]) * std::max(std::fabs(r.check.reduced[i]), std::fabs(r.check.full[i]));
    out.push_back(MakeRailCheck(Str("rail on pads: error with the static correction, n = ", n, " modes"),
                       "mode-acceleration identity: exact but for round-off", r.error_with, 0.0,
                       4 * kRailEps * bound / std::fabs(r.full), true, ""));
    if (n != 20) continue;
    const double g = corr.ResidualFlexibility(a)(0, 0);
    const Vector flex = ta.cwiseAbs2().cwiseQuotient(w2);
    out.push_back(MakeRailCheck("rail on pads: residual flexibility at the wheel, n = 20",
                       "tail of the dense spectrum", g * 1e9, flex.tail(w2.size() - n).sum() * 1e9,
                       10 * kappa_w * kRailEps * flex.sum() * 1e9, true, "mm/MN"));
    const Vector full_dense = Matrix(s.stiffness).llt().solve(f);
    out.push_back(
        MakeRailCheck(Str("rail on pads: full deflection, LDLT vs dense Cholesky, kappa(K) = ", kappa),
             "Eigen dense LLT", 1e3 * r.full, 1e3 * a.dot(full_dense), s.size() * kappa * kRailEps,
             false, "mm"));
  }
  return out;
}

// --- (e) a free rail on a free track ----------------------------------------------------
// rail (5 m, 25 elements) 0.2 m above and 0.75 m beside a concrete track slab (2.4 x
// 0.3 m), tied by lateral, vertical and roll foundations, nothing else: the six rigid
// motions must do no work, |K r| <= ~50 ulp of |K| |r| per row (a row sums ~50
// products): limit 1e-13. the foundation has no longitudinal part, so the rail also
// slides along the track freely: 7 modes at omega = 0; one longitudinal fastening (a node
// spring on ux from a rail node to a coincident node rigid-linked to the track) leaves 6.
// a mode counts as zero when omega^2 <= 1e-8 of the 10th (elastic) one.
Checks RailTrackRigidModeChecks() {
  Checks out;
  for (int tie = 0; tie < 2; ++tie) {
    st::Model m = RailModel();
    m.sections.push_back(st::RectangleSection(2, 2.4, 0.3));
    const st::LineFoundation f{3e7, 6e7, 1e5, 0, 0, 0, 2};
    AddLine(m, 1, 0, 25, 5.0, Vector3d(0, 0.75, 0.2), Vector3d::UnitX(), f);
    AddLine(m, 2, 100, 25, 5.0, Vector3d::Zero(), Vector3d::UnitX(), std::nullopt, 2, 2);
    if (tie) {
      m.AddNode(300, 0.0, 0.75, 0.2);
      m.rigid_links.push_back({1, 100, 300});
      m.node_springs.push_back({1, 0, 300, st::kUx, 2e7, 0.0});
    }
    const st::AssembledStructure s = st::Assemble(m);
    double worst = 0;
    for (int r = 0; r < 6; ++r) {
      const Vector3d e = Vector3d::Unit(r % 3), zero = Vector3d::Zero();
      const Vector q = RigidField(m, s, r < 3 ? e : zero, r < 3 ? zero : e, Vector3d(1, -0.5, 0.3));
      const Vector kr = s.stiffness * q;
      const Vector scale = s.stiffness.cwiseAbs() * q.cwiseAbs();
      for (int i = 0; i < kr.size(); ++i)
        if (scale[i] > 0) worst = std::max(worst, std::fabs(kr[i]) / scale[i]);
    }
    if (tie)
      out.push_back(MakeRailCheck("free rail on a free track: K r of the 6 rigid motions",
                         "rigid motions do no work", worst, 0.0, 1e-13, true, "relative"));
    modal::ModalOptions o;
    o.n_modes = 10;
    o.shift_rad2_per_s2 = -1.0;
    const modal::Modes modes = modal::SolveModes(s.stiffness, s.mass, o);
    int zero = 0;
    double largest_zero = 0;
    for (int i = 0; i < modes.size(); ++i)
      if (std::fabs(modes.omega_squared[i]) <= 1e-8 * modes.omega_squared[9]) {
        ++zero;
        largest_zero = std::max(largest_zero, std::fabs(modes.omega_squared[i]));
      }
    std::ostringstream name;
    name << "free rail on a free track" << (tie ? ", longitudinal tie" : "")
         << ": modes at omega = 0 (largest |omega^2| " << largest_zero << ", next "
         << modes.omega_squared[zero] << " rad^2/s^2)";
    out.push_back(MakeRailCheck(name.str(), "6 rigid motions (+1 longitudinal slide without a tie)", zero,
                       tie ? 6 : 7, 0.0, true, ""));
  }
  return out;
}

Checks RailChecks() {
  Checks out;
  for (const Checks& c : {RailFoundationChecks(), RailMapChecks(), RailOnTrackChecks(),
                          StaticCorrectionChecks(), RailTrackRigidModeChecks()})
    out.insert(out.end(), c.begin(), c.end());
  return out;
}

}  // namespace rq::verification
