#include "verification/nonlinear_spring_checks.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/types.h"
#include "core/nonlinear_springs.h"
#include "core/structure/assembly.h"
#include "core/structure/model.h"
#include "core/structure/spring_terms.h"
#include "solvers/exact_modal.h"
#include "solvers/newmark.h"
#include "solvers/sundials_cvode.h"
#include "solvers/sundials_ida.h"

namespace rq::verification {
namespace {

const char* kGroup = "nonlinear spring";

Check MakeSpringCheck(const std::string& name, const std::string& reference, double computed,
           double expected, double limit, bool absolute, const std::string& unit) {
  Check c;
  c.group = kGroup;
  c.name = name;
  c.reference = reference;
  c.computed = computed;
  c.expected = expected;
  c.limit = limit;
  c.absolute = absolute;
  c.unit = unit;
  return c;
}

DeformationMap UnitMap(int n, int i) {
  DeformationMap g;
  g.size = n;
  g.index = {i};
  g.weight = {1.0};
  return g;
}

// drives a term on one dof along a path of deformations, committing after every point.
class Pusher {
 public:
  explicit Pusher(const ForceTerm& term)
      : term_(term), q_(Vector::Zero(1)), v_(Vector::Zero(1)), f_(Vector::Zero(1)) {
    hist_.assign(static_cast<size_t>(term.HistorySize()), 0.0);
    if (!hist_.empty()) term.InitHistory(hist_.data());
  }
  // F at d (the tension: f = -F on the dof), then the history committed at d.
  double Go(double d) {
    q_[0] = d;
    f_.setZero();
    term_.AddForceWithHistory(0.0, q_, v_, hist_.data(), f_);
    term_.CommitHistory(0.0, q_, v_, hist_.data());
    energy_ += 0.5 * (-f_[0] + last_f_) * (d - last_d_);
    last_d_ = d;
    last_f_ = -f_[0];
    return last_f_;
  }
  // straight to d in `steps` equal increments; returns F at d.
  double To(double d, int steps) {
    const double d0 = last_d_;
    for (int k = 1; k <= steps; ++k) Go(d0 + (d - d0) * k / steps);
    return last_f_;
  }
  // trapezoidal work of F along the path so far, J.
  double energy() const { return energy_; }
  void ResetEnergy() { energy_ = 0.0; }

 private:
  const ForceTerm& term_;
  Vector q_, v_, f_;
  std::vector<double> hist_;
  double energy_ = 0.0, last_d_ = 0.0, last_f_ = 0.0;
};

std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

Checks SpringLawChecks() {
  Checks out;
  const double k1 = 1e6, fy = 1e4, dy = fy / k1, da = 4 * dy;
  const int steps = 2000;  // per excursion of 2 d_a
  const double delta = 2 * da / steps;
  // trapezoidal work of a piecewise-linear F(d): exact between kinks; a kink with slope
  // change dk inside an increment delta errs by at most dk delta^2 / 8
  const double kink_error = (k1 - 0.0) * delta * delta / 8;

  {  // bilinear elastic, k2 = 0.2 k1
    SpringParameters p{k1, fy, 0.2 * k1, 0.0};
    BilinearSpringTerm t("bilinear", UnitMap(1, 0), p);
    Pusher push(t);
    push.To(da, steps / 2);
    out.push_back(MakeSpringCheck("bilinear: F(3 d_y), back from 4 d_y", "F_y + k2 (d - d_y)", push.To(3 * dy, 1),
                       fy + 0.2 * k1 * 2 * dy, 1e-14, false, "N"));
    push.To(da, 1);
    push.ResetEnergy();
    push.To(-da, steps);
    push.To(da, steps);
    out.push_back(MakeSpringCheck("bilinear: work over a closed cycle +-4 d_y", "elastic: 0 (the path retraces)",
                       push.energy(), 0.0, 1e-9 * fy * da, true, "J"));
  }
  {  // gap, both directions, dashpot
    const double gap = 0.02, c = 300.0;
    GapSpringTerm up("gap +1", UnitMap(1, 0), k1, gap, +1, c);
    GapSpringTerm dn("gap -1", UnitMap(1, 0), k1, gap, -1, c);
    out.push_back(MakeSpringCheck("gap +1: F at d = 1.5 gap, d' = 0.1", "k1 (d - gap) + c d'",
                       up.SpringForce(1.5 * gap, 0.1), k1 * 0.5 * gap + c * 0.1, 1e-14, false, "N"));
    out.push_back(MakeSpringCheck("gap +1: F at d = 0.5 gap (open)", "0", up.SpringForce(0.5 * gap, 0.1), 0.0,
                       0.0, true, "N"));
    out.push_back(MakeSpringCheck("gap -1: F at d = -1.5 gap, d' = -0.1", "k1 (d + gap) + c d'",
                       dn.SpringForce(-1.5 * gap, -0.1), -k1 * 0.5 * gap - c * 0.1, 1e-14, false,
                       "N"));
    out.push_back(MakeSpringCheck("gap -1: F at d = +1.5 gap (open)", "0", dn.SpringForce(1.5 * gap, 0.0), 0.0,
                       0.0, true, "N"));
  }
  for (const double ratio : {0.1, 0.0}) {  // hysteretic, kinematic hardening and EPP
    const double k2 = ratio * k1, c_off = fy * (1 - k2 / k1);
    SpringParameters p{k1, fy, k2, 0.0};
    HystereticSpringTerm t("hysteretic", UnitMap(1, 0), p);
    Pusher push(t);
    const std::string tag = ratio > 0 ? "hysteretic k2 = 0.1 k1: " : "hysteretic k2 = 0: ";
    push.To(3 * dy, 3 * steps / 8);
    out.push_back(MakeSpringCheck(tag + "F(3 d_y), first loading", "envelope F_y + k2 (d - d_y)",
                       push.To(3 * dy, 1), fy + k2 * 2 * dy, 1e-13, false, "N"));
    const double fmax = push.To(da, steps / 8);
    out.push_back(MakeSpringCheck(tag + "F(+d_a), d_a = 4 d_y", "k2 d_a + F_y (1 - k2/k1)", fmax,
                       k2 * da + c_off, 1e-13, false, "N"));
    // back by 1.5 d_y: still elastic (the elastic range is 2 F_y wide)
    out.push_back(MakeSpringCheck(tag + "F(d_a - 1.5 d_y) after the reversal", "F_max - 1.5 F_y (elastic)",
                       push.To(da - 1.5 * dy, 300), fmax - 1.5 * fy, 1e-12, false, "N"));
    out.push_back(MakeSpringCheck(tag + "F(d_a - 3 d_y) after the reversal", "lower branch k2 d - F_y (1 - k2/k1)",
                       push.To(da - 3 * dy, 300), k2 * (da - 3 * dy) - c_off, 1e-12, false, "N"));
    const double fmin = push.To(-da, steps);
    out.push_back(MakeSpringCheck(tag + "F(-d_a)", "-(k2 d_a + F_y (1 - k2/k1))", fmin, -(k2 * da + c_off),
                       1e-13, false, "N"));
    push.To(da, steps);  // the first full cycle ends at +d_a
    push.ResetEnergy();
    push.To(-da, steps);
    push.To(da, steps);
    const double loop = 4 * c_off * (da - dy);
    // 4 kinks in the loop
    out.push_back(MakeSpringCheck(tag + "dissipated energy per cycle +-4 d_y",
                       "loop area 4 F_y (1 - k2/k1)(d_a - d_y)", push.energy(), loop,
                       4 * kink_error / loop + 1e-12, false, "J"));
  }
  return out;
}

namespace {

struct SdofRun {
  double d, v, history0;
  int64_t steps, events;
};

SdofRun RunSdof(Integrator& integrator, const SecondOrderSystem& sys, double h, int64_t n,
                double v0) {
  State s = MakeState(1, 0.0, h);
  s.v[0] = v0;
  integrator.Initialize(sys, s);
  integrator.AdvanceTo(s, n);
  const double d = s.q[0] + (s.q_lo.size() == 1 ? s.q_lo[0] : 0.0);
  const double v = s.v[0] + (s.v_lo.size() == 1 ? s.v_lo[0] : 0.0);
  return {d, v, s.history.size() > 0 ? s.history[0] : 0.0, integrator.stats().steps,
          integrator.stats().events};
}

}  // namespace

Checks ElastoPlasticSdofChecks() {
  const double omega = 2 * kPi, k1 = omega * omega, dy = 0.01, fy = k1 * dy;
  const double v0 = std::sqrt(5.0) * omega * dy, t_end = 5.0;
  const double t_peak = std::asin(1 / std::sqrt(5.0)) / omega + 2 / omega;
  const double d_exact = 2 * dy + dy * std::cos(omega * (t_end - t_peak));
  SecondOrderSystem sys = SecondOrderSystem::Modal(Vector::Zero(1), SparseMatrix(1, 1));
  sys.AddForceTerm(
      std::make_shared<HystereticSpringTerm>("epp", UnitMap(1, 0), SpringParameters{k1, fy, 0, 0}));
  const std::string ref = "energy: d_max = F_y/2k1 + m v0^2/2F_y; free oscillation about d_max - d_y";
  Checks out;
  auto add = [&](const std::string& name, const SdofRun& r, double tol_p, double tol_d) {
    const double amp = std::hypot(r.d - r.history0, r.v / omega);
    std::ostringstream tag;
    tag << name << " (" << r.steps << " steps, " << r.events << " events): ";
    out.push_back(MakeSpringCheck(tag.str() + "plastic deformation", ref, r.history0, 2 * dy, tol_p, true, "m"));
    out.push_back(MakeSpringCheck(tag.str() + "amplitude after yield", "F_y / k1", amp, dy, tol_d, true, "m"));
    out.push_back(MakeSpringCheck(tag.str() + "d(5 s)", "d_max - d_y + d_y cos(omega (t - t_p))", r.d, d_exact,
                       tol_d, true, "m"));
  };
  // order-p methods: phase error <= (omega h)^p / 12 per radian (the trapezoidal rule's
  // period error, the largest of the family), plus (omega h)^p d_y for each of the
  // yield onset, the reversal and the re-touch of the yield surface at the troughs
  auto order_tol = [&](double h, int p, double t) {
    const double e = std::pow(omega * h, p);
    return dy * e * (omega * t / 12 + 2);
  };
  for (const int m : {1, 3}) {
    ExactModalOptions o;
    o.degree = m;
    ExactModal ex(o);
    const double h = m == 1 ? 1.0 / 400 : 1.0 / 50;
    const SdofRun r = RunSdof(ex, sys, h, std::llround(t_end / h), v0);
    add("exact m=" + std::to_string(m) + ", h = T/" + Num(std::round(1 / h)), r,
        order_tol(h, 2 * m, t_peak), order_tol(h, 2 * m, t_end));
  }
  // observed order of the exact scheme with located events: the pieces between events
  // are smooth, so halving h divides the error by 2^(2m). at (omega h)^2 <= 4e-3 the next
  // term of the error series changes the observed order by O((omega h)^2 / ln 2) < 0.01;
  // the limit 0.15 leaves room for the events' own location error (1e-15 h)
  for (const int m : {1, 2}) {
    ExactModalOptions o;
    o.degree = m;
    double err[2];
    const double h0 = m == 1 ? 1.0 / 200 : 1.0 / 100;
    for (int k = 0; k < 2; ++k) {
      ExactModal ex(o);
      const double h = h0 / (1 << k);
      err[k] = std::abs(RunSdof(ex, sys, h, std::llround(t_end / h), v0).d - d_exact);
    }
    std::ostringstream name;
    name << "exact m=" << m << ": observed order of d(5 s), h = T/" << std::round(1 / h0)
         << " and T/" << std::round(2 / h0) << " (errors " << err[0] << ", " << err[1] << " m)";
    out.push_back(MakeSpringCheck(name.str(), "2m for the exact scheme of degree m",
                       std::log2(err[0] / err[1]), 2.0 * m, 0.15, true, ""));
  }
  {
    Newmark nm(NewmarkOptions::AverageAcceleration());
    const double h = 1.0 / 400;
    add("newmark average acceleration, h = T/400", RunSdof(nm, sys, h, std::llround(t_end / h), v0),
        order_tol(h, 2, t_peak), order_tol(h, 2, t_end));
  }
  // adaptive: at most steps (rtol |y| + atol) of local error, the y of d and of v/omega;
  // plus the path within an internal step (a reversal seen at its end): d'' h_max^2 / 2
  const double rtol = 1e-10, atol = 1e-12, h_max = 1.0 / 1000, grid = 1.0 / 100;
  auto adaptive_tol = [&](int64_t steps) {
    return steps * (rtol * (3 * dy + v0 / omega) + atol * (1 + 1 / omega)) +
           0.5 * fy * h_max * h_max;
  };
  {
    CvodeOptions o;
    o.rtol = rtol;
    o.atol = atol;
    o.max_step_s = h_max;
    Cvode cv(o);
    const SdofRun r = RunSdof(cv, sys, grid, std::llround(t_end / grid), v0);
    add("cvode bdf, rtol 1e-10, max step T/1000", r, adaptive_tol(r.steps), adaptive_tol(r.steps));
  }
  {
    IdaOptions o;
    o.rtol = rtol;
    o.atol = atol;
    o.max_step_s = h_max;
    Ida ida(o);
    const SdofRun r = RunSdof(ida, sys, grid, std::llround(t_end / grid), v0);
    add("ida, rtol 1e-10, max step T/1000", r, adaptive_tol(r.steps), adaptive_tol(r.steps));
  }
  return out;
}

Checks GapBounceChecks() {
  const double gap = 0.05, v0 = 0.5, omega_c = 20 * kPi, k1 = omega_c * omega_c, t_end = 0.3;
  const double t_out = gap / v0 + kPi / omega_c;  // the gap opens again
  const double d_exact = gap - v0 * (t_end - t_out), v_exact = -v0;
  SecondOrderSystem sys = SecondOrderSystem::Modal(Vector::Zero(1), SparseMatrix(1, 1));
  sys.AddForceTerm(std::make_shared<GapSpringTerm>("gap", UnitMap(1, 0), k1, gap, +1, 0.0));
  Checks out;
  for (const int m : {1, 3}) {
    ExactModalOptions o;
    o.degree = m;
    ExactModal ex(o);
    const double h = m == 1 ? 0.0005 : 0.002;
    const SdofRun r = RunSdof(ex, sys, h, std::llround(t_end / h), v0);
    // the contact half-wave (pi radians) by an order-2m method: phase error
    // (omega_c h)^2m / 12 per radian plus (omega_c h)^2m for the located switches
    const double tol_v = v0 * std::pow(omega_c * h, 2 * m) * (kPi / 12 + 2);
    const double tol_d = tol_v * (1 / omega_c + (t_end - t_out));
    std::ostringstream tag;
    tag << "gap bounce, exact m=" << m << ", h = " << h << " s: ";
    out.push_back(MakeSpringCheck(tag.str() + "switching events located", "contact and release", r.events, 2,
                       0.0, true, ""));
    out.push_back(MakeSpringCheck(tag.str() + "rebound velocity", "-v0 (elastic contact)", r.v, v_exact, tol_v,
                       true, "m/s"));
    out.push_back(MakeSpringCheck(tag.str() + "d(0.3 s)", "gap - v0 (t - t1 - pi/omega_c)", r.d, d_exact, tol_d,
                       true, "m"));
  }
  return out;
}

namespace {

namespace st = structure;

st::Model TwoMassModel() {
  st::Model m;
  m.AddNode(1, 0, 0, 0);
  m.AddNode(2, 1, 0, 0);
  for (int id : {1, 2}) {
    m.Fix(id, {st::kUy, st::kUz, st::kRx, st::kRy, st::kRz});
    st::PointMass pm;
    pm.id = id;
    pm.node = id;
    pm.mass_kg = 1000.0;
    m.point_masses.push_back(pm);
  }
  st::GroundSpring g;
  g.id = 1;
  g.node = 1;
  g.dof = st::kUx;
  g.stiffness_N_per_m = 4e5;
  m.springs.push_back(g);
  st::NodeSpring ns;
  ns.id = 1;
  ns.node_i = 1;
  ns.node_j = 2;
  ns.dof = st::kUx;
  ns.stiffness_N_per_m = 2e5;
  m.node_springs.push_back(ns);
  st::NonlinearSpring hy;
  hy.id = 7;
  hy.node_i = 1;
  hy.node_j = 2;
  hy.dof = st::kUx;
  hy.law = st::NonlinearSpring::Law::kHysteretic;
  hy.stiffness_N_per_m = 1e5;
  hy.yield_force_N = 2e3;
  hy.post_yield_stiffness_N_per_m = 1e4;
  hy.damping_N_s_per_m = 50.0;
  m.nonlinear_springs.push_back(hy);
  st::NonlinearSpring gp;
  gp.id = 8;
  gp.node_i = 2;
  gp.dof = st::kUx;
  gp.law = st::NonlinearSpring::Law::kGap;
  gp.stiffness_N_per_m = 1e6;
  gp.gap_m = 0.04;
  m.nonlinear_springs.push_back(gp);
  return m;
}

}  // namespace

Checks FullModalSpringChecks() {
  const st::Model model = TwoMassModel();
  const st::AssembledStructure s = st::Assemble(model);
  const int n = s.size();
  SecondOrderSystem full(s.mass, s.damping, s.stiffness);
  for (auto& t : st::BuildSpringTerms(model, s)) full.AddForceTerm(t);
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> eig(Matrix(s.stiffness), Matrix(s.mass));
  const Matrix phi = eig.eigenvectors();  // (n x n), M-normalised
  SecondOrderSystem modal = SecondOrderSystem::Modal(eig.eigenvalues(), SparseMatrix(n, n));
  for (auto& t : st::BuildModalSpringTerms(model, s, phi)) modal.AddForceTerm(t);

  const double h = 1e-3, t_end = 2.0;
  const int64_t steps = std::llround(t_end / h);
  const int eq2 = s.Equation(2, st::kUx);
  State qf = MakeState(n, 0.0, h);
  qf.v[eq2] = 1.0;
  State qm = MakeState(n, 0.0, h);
  qm.v = phi.transpose() * Matrix(s.mass) * qf.v;
  Newmark a(NewmarkOptions::AverageAcceleration()), b(NewmarkOptions::AverageAcceleration());
  a.Initialize(full, qf);
  b.Initialize(modal, qm);
  double max_u2 = 0.0;  // node 2 ux, the gap spring's deformation
  for (int64_t k = 1; k <= steps; ++k) {
    a.AdvanceTo(qf, k);
    max_u2 = std::max(max_u2, qf.q[eq2]);
  }
  b.AdvanceTo(qm, steps);
  const Vector back = phi * qm.q;
  // every step converges to a force residual of 1e-12 relative; N such errors add at most
  // linearly: 2000 x 1e-12 = 2e-9, x 5 for the two runs and the transformation round-off
  const double limit = 5 * steps * 1e-12;
  const double scale = qf.q.cwiseAbs().maxCoeff();
  Checks out;
  out.push_back(MakeSpringCheck("2 dof, newmark full vs modal (all modes): max |q| difference at 2 s / max |q|",
                     "Newmark commutes with q = phi z", (qf.q - back).cwiseAbs().maxCoeff() / scale,
                     0.0, limit, true, ""));
  out.push_back(MakeSpringCheck("2 dof, newmark full vs modal: plastic deformation of spring 7",
                     "the same spring in both coordinates", qm.history[0], qf.history[0], limit,
                     false, "m"));
  // the run must yield: the plastic deformation is at least a tenth of d_y
  out.push_back(MakeSpringCheck("2 dof: spring 7 yielded (|d_p| / d_y >= 0.1)", "the check must bite",
                     std::abs(qf.history[0]) / 0.02 >= 0.1 ? 1.0 : 0.0, 1.0, 0.0, true, ""));
  out.push_back(MakeSpringCheck("2 dof: the 0.04 m gap of spring 8 closed (max u2 / gap >= 1)",
                     "the check must bite", max_u2 / 0.04 >= 1.0 ? 1.0 : 0.0, 1.0, 0.0, true, ""));
  return out;
}

Checks NonlinearSpringChecks() {
  Checks out;
  for (Checks (*f)() :
       {&SpringLawChecks, &ElastoPlasticSdofChecks, &GapBounceChecks, &FullModalSpringChecks}) {
    Checks c = f();
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

}  // namespace rq::verification
