#include "verification/beam_checks.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>

#include "core/types.h"
#include "core/modal/modal_analysis.h"
#include "core/structure/assembly.h"
#include "core/structure/model.h"
#include "core/structure/sections.h"

namespace rq::verification {
namespace {

namespace st = structure;
using st::Model;
using st::Section;

constexpr double kE = 2.1e11;    // Pa, steel
constexpr double kRho = 7850.0;  // kg/m^3
constexpr double kNu = 0.3;

void AddSteel(Model& m, int id = 1, double density = kRho, double e = kE) {
  st::Material mat;
  mat.id = id;
  mat.youngs_modulus_Pa = e;
  mat.poisson_ratio = kNu;
  mat.density_kg_per_m3 = density;
  m.materials.push_back(mat);
}

modal::Modes Solve(const Model& model, int n_modes, double shift = 0.0) {
  const st::AssembledStructure s = st::Assemble(model);
  modal::ModalOptions o;
  o.n_modes = n_modes;
  o.shift_rad2_per_s2 = shift;
  o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
  return modal::SolveModes(s.stiffness, s.mass, o);
}

// a straight beam along global x in n_el elements, bending in the x-y plane only (ux,
// uz, rx, ry held at every node; the local y axis is global y, so Iz and Ay act).
Model PlanarBeam(int n_el, double length, const Section& sec) {
  Model m;
  AddSteel(m);
  m.sections.push_back(sec);
  for (int i = 0; i <= n_el; ++i) {
    m.AddNode(i, length * i / n_el, 0.0, 0.0);
    m.Fix(i, {st::kUx, st::kUz, st::kRx, st::kRy});
  }
  for (int e = 0; e < n_el; ++e)
    m.beams.push_back({e, e, e + 1, 1, sec.id, Eigen::Vector3d(0, 1, 0)});
  return m;
}

double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200; ++it) {
    const double c = 0.5 * (a + b), fc = f(c);
    if ((fc < 0) == (fa < 0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}

// "<what> <n>" (built with a stream: GCC 12 warns falsely on "literal" + std::string)
std::string Numbered(const std::string& what, int n) {
  std::ostringstream os;
  os << what << n;
  return os.str();
}

Check Frequency(const std::string& name, const std::string& reference, double got, double want,
                double limit) {
  Check c;
  c.group = "beam";
  c.name = name;
  c.reference = reference;
  c.computed = got;
  c.expected = want;
  c.limit = limit;
  c.unit = "rad/s";
  return c;
}

// --- Euler-Bernoulli bending -----------------------------------------------------------
// omega_n = (beta_n L)^2 sqrt(E I / (rho A L^4)), beta_n L the roots of
// 1 + cos x cosh x = 0 (cantilever: 1.8751, 4.6941, 7.8548) and n pi (simply supported)
// (Blevins (1979) ch. 8). limit: the 0.5 %; the Hermite cubic with consistent
// mass converges as (beta h)^4, and with 20 elements beta h <= 0.40 for the third mode.
constexpr int kBeamElements = 20;
constexpr double kBeamLength = 10.0;

Section SlenderSection() { return st::RectangleSection(1, 0.3, 0.5); }

double EulerBernoulliScale(const Section& s, double length) {
  return std::sqrt(kE * s.iz_m4 / (kRho * s.area_m2 * std::pow(length, 4)));
}

void CantileverAndSimplySupported(Checks& out) {
  const double scale = EulerBernoulliScale(SlenderSection(), kBeamLength);
  {
    Model m = PlanarBeam(kBeamElements, kBeamLength, SlenderSection());
    m.Fix(0, {st::kUy, st::kRz});
    const Vector w = Solve(m, 3).omega();
    const auto f = [](double x) { return 1.0 + std::cos(x) * std::cosh(x); };
    const double guesses[3] = {1.8751, 4.6941, 7.8548};
    for (int n = 0; n < 3; ++n) {
      const double bl = Bisect(f, guesses[n] - 0.1, guesses[n] + 0.1);
      out.push_back(Frequency(Numbered("cantilever, 20 elements, mode ", n + 1),
                              "Euler-Bernoulli, Blevins (1979)", w[n], bl * bl * scale, 5e-3));
    }
  }
  {
    Model m = PlanarBeam(kBeamElements, kBeamLength, SlenderSection());
    m.Fix(0, {st::kUy});
    m.Fix(kBeamElements, {st::kUy});
    const Vector w = Solve(m, 3).omega();
    for (int n = 1; n <= 3; ++n)
      out.push_back(Frequency(Numbered("simply supported, 20 elements, mode ", n),
                              "Euler-Bernoulli (n pi)^2", w[n - 1],
                              std::pow(n * kPi, 2) * scale, 5e-3));
  }
}

// --- Timoshenko shear and rotary inertia -----------------------------------------------
// simply supported Timoshenko beam, w = W sin(kx), psi = Psi cos(kx), k = n pi / L
// (Timoshenko (1921); Han, Benaroya & Wei (1999)):
//   (kGA k^2 - rho A w2)(E I k^2 + kGA - rho I w2) - (kGA k)^2 = 0,   w2 = omega^2,
// the lower root is the flexural one. the element interpolates the exact static
// Timoshenko solution, so only the mass discretisation, O((kh)^4), errs: 1 % holds with
// margin. the check only means something if shear matters: at L/h = 5 the two theories
// differ by about 6 %, which the second check states.
void DeepBeam(Checks& out) {
  const double length = 2.0, depth = 0.4;
  Section sec = st::RectangleSection(1, depth, 0.2);  // depth along local y (Iz bending)
  sec.shear_area_y_m2 = sec.shear_area_z_m2 = st::kShearCoefficientRectangle * sec.area_m2;
  Model m = PlanarBeam(kBeamElements, length, sec);
  m.Fix(0, {st::kUy});
  m.Fix(kBeamElements, {st::kUy});
  const double got = Solve(m, 1).omega()[0];
  const double g = kE / (2.0 * (1.0 + kNu)), k = kPi / length;
  const double ra = kRho * sec.area_m2, ri = kRho * sec.iz_m4;
  const double s = g * sec.shear_area_y_m2, ei = kE * sec.iz_m4;
  const double b = ra * (ei * k * k + s) + ri * s * k * k;
  const double w2 =
      (b - std::sqrt(b * b - 4.0 * ra * ri * s * ei * std::pow(k, 4))) / (2.0 * ra * ri);
  const double timoshenko = std::sqrt(w2);
  const double euler = kPi * kPi * EulerBernoulliScale(sec, length);
  out.push_back(Frequency("deep simply supported beam (L/h = 5), mode 1",
                          "Timoshenko (1921) closed form", got, timoshenko, 1e-2));
  Check gap;
  gap.group = "beam";
  gap.name = "the same beam: relative difference of the two theories";
  gap.reference = "Euler-Bernoulli vs Timoshenko closed forms: must be >= 3 %";
  gap.computed = 1.0 - timoshenko / euler;
  gap.at_least = true;
  gap.limit = 0.03;
  gap.unit = "ratio";
  out.push_back(gap);
}

// --- axial bar -------------------------------------------------------------------------
// fixed-free bar: omega_n = (2n - 1) pi / (2L) sqrt(E / rho). the discrete chain of n
// linear elements of length h has exactly sinusoidal modes with the same k, at
//   consistent: omega^2 = 6 c^2 / h^2 (1 - cos kh) / (2 + cos kh),
//   lumped:     omega = 2 c / h sin(kh / 2)
// (the two-node bar's dispersion relation), so those hold to the Lanczos tolerance
// (1e-9 here).
void Bar(Checks& out) {
  const int n_el = 20;
  const double length = 10.0, h = length / n_el, c = std::sqrt(kE / kRho);
  for (auto kind : {st::MassKind::kConsistent, st::MassKind::kLumped}) {
    Model m;
    m.mass_kind = kind;
    AddSteel(m);
    m.sections.push_back(st::CircleSection(1, 0.05));
    for (int i = 0; i <= n_el; ++i) m.AddNode(i, i * h, 0.0, 0.0);
    for (int i = 1; i <= n_el; ++i) m.Fix(i, {st::kUy, st::kUz});
    m.Fix(0, {st::kUx, st::kUy, st::kUz});
    for (int e = 0; e < n_el; ++e) m.trusses.push_back({e, e, e + 1, 1, 1});
    const Vector w = Solve(m, 2).omega();
    const bool consistent = kind == st::MassKind::kConsistent;
    for (int n = 1; n <= 2; ++n) {
      const double kh = (2 * n - 1) * kPi / (2 * length) * h;
      const double discrete =
          consistent ? std::sqrt(6 * c * c / (h * h) * (1 - std::cos(kh)) / (2 + std::cos(kh)))
                     : 2 * c / h * std::sin(kh / 2);
      Check ch = Frequency(Numbered(consistent ? "fixed-free bar, consistent mass, mode "
                                      : "fixed-free bar, lumped mass, mode ",
                           n),
                           "discrete dispersion relation of the 2-node bar", w[n - 1], discrete,
                           1e-9);
      ch.group = "truss";
      out.push_back(ch);
    }
  }
}

// --- free-free beam in an arbitrary direction ------------------------------------------
// 6 rigid-body modes at omega = 0, then the first elastic bending about the weak axis:
// beta L = 4.7300 (root of 1 - cos x cosh x = 0, Blevins ch. 8), 0.5 %.
void FreeFree(Checks& out) {
  Model m;
  AddSteel(m);
  m.sections.push_back(SlenderSection());
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, 3).normalized();
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector3d x = dir * kBeamLength * i / 10.0;
    m.AddNode(i, x[0], x[1], x[2]);
  }
  for (int e = 0; e < 10; ++e) m.beams.push_back({e, e, e + 1, 1, 1, Eigen::Vector3d(0, 0, 1)});
  const modal::Modes modes = Solve(m, 8, -1.0);
  const double first_elastic = std::sqrt(modes.omega_squared[6]);
  const Section sec = SlenderSection();
  const double weak = std::min(sec.iy_m4, sec.iz_m4);
  const double bl = Bisect([](double x) { return 1.0 - std::cos(x) * std::cosh(x); }, 4.6, 4.8);
  const double want =
      bl * bl * std::sqrt(kE * weak / (kRho * sec.area_m2 * std::pow(kBeamLength, 4)));
  Check rigid;
  rigid.group = "beam";
  rigid.name = "free-free 3D beam: largest omega of the 6 rigid modes / first elastic";
  rigid.reference = "rigid-body motion: 0";
  rigid.computed = std::sqrt(modes.omega_squared.head(6).cwiseAbs().maxCoeff()) / first_elastic;
  rigid.expected = 0.0;
  rigid.absolute = true;
  rigid.limit = 1e-3;
  rigid.unit = "ratio";
  out.push_back(rigid);
  out.push_back(Frequency("free-free 3D beam, first elastic mode", "Euler-Bernoulli beta L = 4.730",
                          first_elastic, want, 5e-3));
}

// --- portal frame ----------------------------------------------------------------------
// rigid girder of mass m on two fixed-fixed columns of height h: k = 2 x 12 E I / h^3,
// omega = sqrt(24 E I / (h^3 m)) (Chopra (2012) §1.3), the shear-building idealisation:
// rigid girder, axially rigid columns. here the girder has 1e4 E (bending,
// slope-deflection: k lower by 3 / (6 rho + 4) = 2.5e-5 for rho = E_g I_g h / (E I L) =
// 2e4; axial: ~1e-6), the columns 1e4 A (shortening under the overturning couple:
// ~12 I / (A L^2) = 2.5e-7) and 1e-10 rho: omega is off by ~1.3e-5 in all, so 1e-4.
void Portal(Checks& out) {
  const double h = 4.0, span = 6.0;
  Model m;
  AddSteel(m, 1, kRho * 1e-10);    // columns: (nearly) massless
  AddSteel(m, 2, kRho, 1e4 * kE);  // girder: stiff in bending and axially
  Section col = st::RectangleSection(1, 0.3, 0.3);
  col.area_m2 *= 1e4;
  const Section girder = st::RectangleSection(2, 0.4, 0.4);
  m.sections = {col, girder};
  for (int i = 0; i <= 2; ++i) {
    m.AddNode(i, 0.0, h * i / 2, 0.0);
    m.AddNode(10 + i, span, h * i / 2, 0.0);
  }
  m.AddNode(20, span / 2, h, 0.0);
  for (const auto& n : m.nodes) m.Fix(n.id, {st::kUz, st::kRx, st::kRy});
  m.FixAll(0);
  m.FixAll(10);
  const Eigen::Vector3d ref_col(1, 0, 0), ref_girder(0, 1, 0);
  m.beams.push_back({1, 0, 1, 1, 1, ref_col});
  m.beams.push_back({2, 1, 2, 1, 1, ref_col});
  m.beams.push_back({3, 10, 11, 1, 1, ref_col});
  m.beams.push_back({4, 11, 12, 1, 1, ref_col});
  m.beams.push_back({5, 2, 20, 2, 2, ref_girder});
  m.beams.push_back({6, 20, 12, 2, 2, ref_girder});
  const double got = Solve(m, 1).omega()[0];
  const double girder_mass = kRho * girder.area_m2 * span;
  out.push_back(Frequency("portal frame sway", "shear building, Chopra (2012) §1.3", got,
                          std::sqrt(24.0 * kE * col.iz_m4 / (h * h * h * girder_mass)), 1e-4));
  out.back().group = "frame";
}

}  // namespace

Checks BeamChecks() {
  Checks out;
  CantileverAndSimplySupported(out);
  DeepBeam(out);
  Bar(out);
  FreeFree(out);
  Portal(out);
  return out;
}

}  // namespace rq::verification
