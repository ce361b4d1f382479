// the train on the rails of a flexible structure (core/coupled/train_on_structure.h)
// against independent answers. the structure is small and built here: two simply
// supported Euler-Bernoulli beams (the rail lines at y = +-0.75 m, the Shinkansen car's
// contact half-span), 50 m long, 1 m elements, axial and twist DOFs held, so that ALL its
// modes can be kept and the modal structure is exact for statics. references:
//   - the weight of the car, sum m g, and W / 8 per wheel (symmetric, statically
//     determinate car);
//   - the full model's static solution K u = f (Eigen SimplicialLDLT on the assembled K)
//     for the wheel loads at the wheels' stations;
//   - the closed-form deflection of a simply supported beam under point loads (Hermite
//     beam elements are exact at the nodes, so the mid-span node is exact);
//   - the same coupled system integrated by Newmark (average acceleration).
#include "railquake_config.h"
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/contact/profile_presets.h"
#include "core/contact/wheel_rail_builder.h"
#include "core/coupled/train_on_structure.h"
#include "core/modal/modal_analysis.h"
#include "core/structure/assembly.h"
#include "core/structure/model.h"
#include "core/structure/rail_line.h"
#include "core/train/train_model.h"
#include "studies/io/integrator_config.h"
#include "core/nonlinear_springs.h"
#include "core/structure/spring_terms.h"
#include "core/force_terms.h"
#include "solvers/newmark.h"
#include "studies/run_loop.h"
#include "studies/scenario_study.h"
#include "studies/io/train_file.h"

namespace rq {
namespace {

namespace st = structure;

constexpr double kLength = 50.0;     // m, each beam
constexpr int kElements = 50;        // 1 m elements
constexpr double kBeamE = 3.0e10;        // Pa
constexpr double kI = 5.0;           // m^4, both bending planes
constexpr double kArea = 4.0;        // m^2
constexpr double kDensity = 2500.0;  // kg/m^3 -> 1e4 kg/m
constexpr double kHalfSpan = 0.75;   // m
constexpr int kLeftLine = 1, kRightLine = 2;
constexpr int kMidNode = kElements / 2;  // node index of x = 25 m
constexpr double kA_sine = 5.4;      // m/s^2, the seed's sine (§6.2)

// the slow crossing's step. the exact scheme's fixed point carries the creep forces, whose
// damping f22 / V grows as the speed falls: at 5 m/s, 5e-4 s still converges (2.5 m/s
// does not: |dP| = 2.3 kN after 50 iterations at t = 1 ms), 2e-4 s leaves a margin.
constexpr double kSlowDt = 2e-4;
// of the peak static mid-span deflection: the beam's inertia under a load moving at V
// (speed parameter alpha = V / (2 f1 L) = 5 / (2 * 2.43 * 50) = 0.021, amplification of
// order alpha) and the free vibration started by the run beginning from rest (the moving
// quasi-static state has u' = V du/dx); both are O(alpha). measured: 0.95 % at 5 m/s,
// 0.49 % at 2.5 m/s (linear in V, as the inertia effect should be).
constexpr double kQuasiStaticTol = 0.03;

int NodeId(int line, int i) { return 1000 * line + i; }

st::Model TwoBeams(double i_factor, int elements = kElements) {
  st::Model m;
  st::Material mat;
  mat.id = 1;
  mat.youngs_modulus_Pa = kBeamE;
  mat.poisson_ratio = 0.2;
  mat.density_kg_per_m3 = kDensity;
  m.materials.push_back(mat);
  st::Section sec;
  sec.id = 1;
  sec.area_m2 = kArea;
  sec.iy_m4 = kI * i_factor;
  sec.iz_m4 = kI * i_factor;
  sec.j_m4 = 1.0;  // twist held anyway
  m.sections.push_back(sec);
  for (int line : {kLeftLine, kRightLine}) {
    const double y = line == kLeftLine ? kHalfSpan : -kHalfSpan;
    st::RailLine r;
    r.id = line;
    r.name = line == kLeftLine ? "left rail" : "right rail";
    r.material = 1;
    r.section = 1;
    for (int i = 0; i <= elements; ++i) {
      const int id = NodeId(line, i);
      m.AddNode(id, kLength * i / elements, y, 0.0);
      r.nodes.push_back(id);
      // axial and twist held everywhere (they are not loaded), a simple support
      // (lateral and vertical) at both ends
      if (i == 0 || i == elements)
        m.Fix(id, {st::kUx, st::kUy, st::kUz, st::kRx});
      else
        m.Fix(id, {st::kUx, st::kRx});
    }
    m.rail_lines.push_back(r);
  }
  return m;
}

// deflection at x of a simply supported EB beam under a downward load P at a (m, + down).
double SimplySupported(double P, double a, double x) {
  const double L = kLength, EI = kBeamE * kI;
  if (x > a) return SimplySupported(P, L - a, L - x);
  const double b = L - a;
  return P * b * x * (L * L - b * b - x * x) / (6.0 * L * EI);
}

struct Structure {
  st::Model model;
  st::AssembledStructure assembled;
  std::unique_ptr<st::RailLineMap> left, right;
  coupled::StructureSide side;
  int mid_uz_left = -1, mid_uz_right = -1;
};

// all modes (n_modes < 0) or the lowest n_modes; modal damping zeta in every mode;
// i_factor scales both second moments (the closed form is for 1); `elements` per beam
// (even).
std::unique_ptr<Structure> MakeStructure(int n_modes, double zeta, double i_factor = 1.0,
                                         int elements = kElements) {
  auto s = std::make_unique<Structure>();
  s->model = TwoBeams(i_factor, elements);
  s->assembled = st::Assemble(s->model);
  s->left = std::make_unique<st::RailLineMap>(s->model, s->assembled, kLeftLine);
  s->right = std::make_unique<st::RailLineMap>(s->model, s->assembled, kRightLine);
  modal::ModalOptions o;
  o.n_modes = n_modes < 0 ? s->assembled.size() : n_modes;
  s->side.model = &s->model;
  s->side.assembled = &s->assembled;
  s->side.modes = modal::SolveModes(s->assembled.stiffness, s->assembled.mass, o);
  const int n = s->side.modes.size();
  Triplets c;
  const Vector omega = s->side.modes.omega();
  for (int i = 0; i < n; ++i)
    if (zeta > 0.0) c.emplace_back(i, i, 2.0 * zeta * omega[i]);
  s->side.damping = SparseMatrix(n, n);
  s->side.damping.setFromTriplets(c.begin(), c.end());
  s->mid_uz_left = s->assembled.Equation(NodeId(kLeftLine, elements / 2), st::kUz);
  s->mid_uz_right = s->assembled.Equation(NodeId(kRightLine, elements / 2), st::kUz);
  return s;
}

train::TrainParameters Car(double speed_m_s, int cars = 1) {
  train::TrainParameters p =
      train::ReadTrainFile(std::string(RAILQUAKE_SOURCE_DIR) + "/data/trains/shinkansen_car.json");
  p.speed_m_s = speed_m_s;
  const train::CarParameters car = p.cars.front();
  p.cars.assign(cars, car);
  return p;
}

std::shared_ptr<const contact::WheelRail> Wheel() {
  static const std::shared_ptr<const contact::WheelRail> w = [] {
    contact::WheelRailSetup s;
    s.pair = contact::ShinkansenPair();
    return contact::BuildWheelRail(s);
  }();
  return w;
}

coupled::TrainOnStructure Build(const Structure& s, double speed_m_s, double x_front0,
                                int cars = 1, double transition_m = 2.5,
                                coupled::TrainOnStructureOptions o = {}) {
  o.x_front0_m = x_front0;
  o.left_rail_line = kLeftLine;
  o.right_rail_line = kRightLine;
  o.contact_z_m = 0.0;
  o.transition_m = transition_m;
  return coupled::BuildTrainOnStructure(train::BuildTrain(Car(speed_m_s, cars)), Wheel(), s.side, o);
}

// the full model's static solution for vertical wheel loads P_w (N, + pushing down) at
// arc lengths s_w (even w on the left line, odd on the right).
// Q_w (optional): the lateral force of wheel w on its rail, + toward the field side
// (global +y for the left rail, -y for the right one).
Vector FullStatic(const Structure& s, const std::vector<double>& s_w, const std::vector<double>& P_w,
                  const std::vector<double>* Q_w = nullptr) {
  Vector f = Vector::Zero(s.assembled.size());
  for (size_t w = 0; w < s_w.size(); ++w) {
    const st::RailLineMap& line = w % 2 == 0 ? *s.left : *s.right;
    const double lat = Q_w ? (w % 2 == 0 ? 1.0 : -1.0) * (*Q_w)[w] : 0.0;
    f += line.GeneralizedForce(s_w[w], 0.0, 0.0, {lat, -P_w[w], 0.0});
  }
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(s.assembled.stiffness);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  return ldlt.solve(f);
}

// the closed-form mid-span deflection (m, + up) of one line under its wheels' loads.
double ClosedFormMid(int side, const std::vector<double>& s_w, const std::vector<double>& P_w) {
  double u = 0.0;
  for (size_t w = side; w < s_w.size(); w += 2) u -= SimplySupported(P_w[w], s_w[w], 0.5 * kLength);
  return u;
}

double WorstW8(const std::vector<double>& P, double W) {
  double worst = 0.0;
  for (double p : P) worst = std::max(worst, std::abs(p / (W / 8.0) - 1.0));
  return worst;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------
// 1 + 4: the car at rest, centred on the beams.
// the one contact term's Jacobian (its force's partials over the 8 rail-local inputs by
// differences, chained through the kinematic maps G, G_c and the force map F) against
// central differences of the whole force over every coordinate, on both rail providers.
// the two differ by the differences' truncation and round-off: relative to the largest
// entry, (h / delta)^2 ~ 1e-4 for h = 1e-6 over a Hertz overlap delta ~ 1e-4 m, and
// eps |f| / h ~ 1e-16 1e5 / 1e-6 = 1e-5; the bound 1e-3 leaves room for both.
void ExpectJacobianMatchesForceDifferences(const contact::WheelRailContact& c, double t,
                                           const Vector& x, const Vector& v) {
  const int n = static_cast<int>(x.size());
  Triplets tq, tv;
  c.AddJacobian(t, x, v, tq, tv);
  SparseMatrix jq(n, n), jv(n, n);
  jq.setFromTriplets(tq.begin(), tq.end());
  jv.setFromTriplets(tv.begin(), tv.end());
  const Matrix Jq(jq), Jv(jv);
  Matrix Dq(n, n), Dv(n, n);
  for (int wrt = 0; wrt < 2; ++wrt)
    for (int j = 0; j < n; ++j) {
      const double h = wrt == 0 ? 1e-6 : 1e-4;
      Vector xp = x, xm = x, vp = v, vm = v;
      (wrt == 0 ? xp : vp)[j] += h;
      (wrt == 0 ? xm : vm)[j] -= h;
      Vector fp = Vector::Zero(n), fm = Vector::Zero(n);
      c.AddForce(t, xp, vp, fp);
      c.AddForce(t, xm, vm, fm);
      (wrt == 0 ? Dq : Dv).col(j) = (fp - fm) / (2 * h);
    }
  const double sq = Dq.cwiseAbs().maxCoeff(), sv = Dv.cwiseAbs().maxCoeff();
  std::printf("contact Jacobian (%d coordinates): |J_q| %.3g, |J_q - D_q| / |J_q| %.3g; "
              "|J_v| %.3g, |J_v - D_v| / |J_v| %.3g\n",
              n, sq, (Jq - Dq).cwiseAbs().maxCoeff() / sq, sv,
              (Jv - Dv).cwiseAbs().maxCoeff() / sv);
  ASSERT_GT(sq, 0.0);
  ASSERT_GT(sv, 0.0);
  EXPECT_LT((Jq - Dq).cwiseAbs().maxCoeff(), 1e-3 * sq);
  EXPECT_LT((Jv - Dv).cwiseAbs().maxCoeff(), 1e-3 * sv);
}

TEST(WheelRailContact, JacobianAgainstForceDifferencesOnRigidAndStructureRails) {
  // rigid rails, the train's own DOFs: the static state, moving (V 50 m/s, a lateral and
  // a roll rate on the leading wheelset so that the creep forces are not zero)
  coupled::RigidTrackOptions ro;
  const coupled::TrainOnRigidTrack r =
      coupled::BuildTrainOnRigidTrack(train::BuildTrain(Car(50.0)), Wheel(), ro);
  Vector v = Vector::Zero(r.train.n_dof);
  v[r.train.wheelsets[0].dof[0]] = 0.05;
  v[r.train.wheelsets[0].dof[2]] = 0.01;
  ExpectJacobianMatchesForceDifferences(*r.contact, 0.0, r.q_static, v);
  // the structure's rails (its lowest 10 modes), modal: the rail rows and their convective
  // part join in; a structure rate so that the rails move
  const auto s = MakeStructure(10, 0.0);
  const coupled::TrainOnStructure t = Build(*s, 50.0, 0.5 * kLength + 12.5);
  Vector vx = Vector::Zero(t.x_static.size());
  for (int i = 0; i < t.n_s; ++i) vx[t.n_t + i] = 1e-3 * (i + 1);
  vx.head(t.n_t) = t.phi_t.transpose() * (t.train.mass * v);
  ExpectJacobianMatchesForceDifferences(*t.contact, 0.01, t.x_static, vx);
}

TEST(TrainOnStructure, StaticStateAgainstWeightAndFullModel) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = MakeStructure(-1, 0.0);
  const double centre = 0.5 * kLength;
  const double x_front0 = centre + 12.5;  // the 25 m car's centre at mid-span
  const coupled::TrainOnStructure t = Build(*s, 0.0, x_front0);
  const int nw = t.contact->num_wheels();
  ASSERT_EQ(nw, 8);
  ASSERT_EQ(t.n_s, s->assembled.size()) << "all the structure's modes are kept";
  std::printf("structure: %d free DOFs, %d modes (%.3f .. %.4g Hz); train modes %d; static Newton %d it, residual %.3g N\n",
              s->assembled.size(), t.n_s, s->side.modes.frequency_hz()[0],
              s->side.modes.frequency_hz()[t.n_s - 1], t.n_t, t.static_iterations, t.static_residual_N);

  // weight
  const double W = t.train.total_mass_kg * train::kGravity_m_s2;
  double sum = 0.0;
  for (double p : t.static_wheel_load_N) sum += p;
  const double dev = WorstW8(t.static_wheel_load_N, W);
  std::printf("static: sum of wheel loads %.9g N, weight %.9g N, rel. error %.3g; worst |P/(W/8) - 1| %.3g\n",
              sum, W, std::abs(sum / W - 1.0), dev);
  std::printf("static wheel loads (N), left/right per wheelset:");
  for (int w = 0; w < nw; ++w) std::printf(" %.3f", t.static_wheel_load_N[w]);
  std::printf("\n");
  EXPECT_NEAR(sum / W, 1.0, 1e-9);
  // on the deflected beam the wheelsets of a truck stand at different rail heights; the
  // trucks pitch, and the longitudinal primary springs (their x ends held by the locked
  // x of the wheelsets, 0.145 m below the truck's CG) carry part of the pitch moment, so
  // the two wheelsets of a truck are not loaded equally: W / 8 holds only on level rails
  // (checked below on a 1000 times stiffer beam). what symmetry does fix here: left =
  // right, wheelset 1 = 4 and 2 = 3 (car and beam symmetric about mid-span), W / 2 per truck.
  const auto& P = t.static_wheel_load_N;
  double lr = 0.0;
  for (int i = 0; i < 4; ++i) lr = std::max(lr, std::abs(P[2 * i] - P[2 * i + 1]));
  const double fa = std::max(std::abs(P[0] - P[6]), std::abs(P[2] - P[4]));
  const double truck_front = P[0] + P[1] + P[2] + P[3], truck_rear = P[4] + P[5] + P[6] + P[7];
  std::printf("symmetry: max |left - right| %.3g N, max |ws1 - ws4|, |ws2 - ws3| %.3g N; trucks %.9g and %.9g N of W/2 %.9g N\n",
              lr, fa, truck_front, truck_rear, W / 2);
  EXPECT_LT(lr, 1e-9 * W);
  EXPECT_LT(fa, 1e-7 * W);
  EXPECT_NEAR(truck_front / (W / 2), 1.0, 1e-7);
  EXPECT_NEAR(truck_rear / (W / 2), 1.0, 1e-7);
  EXPECT_LT(dev, 1e-3);
  {
    const auto stiff = MakeStructure(-1, 0.0, 1000.0);
    const coupled::TrainOnStructure ts = Build(*stiff, 0.0, x_front0);
    double sum_s = 0.0;
    for (double p : ts.static_wheel_load_N) sum_s += p;
    const double dev_s = WorstW8(ts.static_wheel_load_N, W);
    std::printf("1000x stiffer beam: sum rel. error %.3g; worst |P/(W/8) - 1| %.3g (flexible / stiff deviation %.4g)\n",
                std::abs(sum_s / W - 1.0), dev_s, dev / dev_s);
    EXPECT_NEAR(sum_s / W, 1.0, 1e-9);
    EXPECT_LT(dev_s, 1e-6);
  }

  // where the wheels are: x_front0 + x_rel (independent of the coupling's WheelX)
  std::vector<contact::WheelReading> r;
  std::vector<coupled::RailUnderWheel> rails;
  State st0 = t.InitialState(0.0, 1e-3);
  t.Read(st0, r, &rails);
  std::vector<double> s_w(nw), P_w(nw);
  for (int w = 0; w < nw; ++w) {
    const double x = x_front0 + t.train.wheelsets[w / 2].x_rel_front_m;
    EXPECT_NEAR(rails[w].x_m, x, 1e-12);
    EXPECT_NEAR(t.rail->WheelX(w, 0.0), x, 1e-12);
    EXPECT_EQ(rails[w].weight, 1.0) << "wheel " << w << " is away from the transitions";
    s_w[w] = x;  // the lines start at x = 0
    P_w[w] = t.static_wheel_load_N[w];
    EXPECT_NEAR(r[w].output.q_z, P_w[w], 1e-9 * W);
  }

  // the coupled static deflection vs the full model's K u = f for the vertical loads
  const Vector u_modal = t.StructureQ(t.x_static);
  const Vector u_full = FullStatic(*s, s_w, P_w);
  double err_v = 0.0, max_v = 0.0;
  for (int eq = 0; eq < s->assembled.size(); ++eq) {
    const int dof = s->assembled.full_dof[eq] % st::kDofsPerNode;
    const double e = std::abs(u_modal[eq] - u_full[eq]);
    if (dof == st::kUz || dof == st::kRy) {  // the vertical plane
      err_v = std::max(err_v, e);
      max_v = std::max(max_v, std::abs(u_full[eq]));
    }
  }
  // the lateral plane: the conical treads push the rails apart; nothing vertical in it
  double lat = 0.0;
  for (int eq = 0; eq < s->assembled.size(); ++eq) {
    const int dof = s->assembled.full_dof[eq] % st::kDofsPerNode;
    if (dof == st::kUy) lat = std::max(lat, std::abs(u_modal[eq]));
  }
  // the whole deflection (both planes) with the wheels' lateral forces Q (wheel_rail.h:
  // + toward the field) put on the rails as well
  std::vector<double> Q_w(nw);
  for (int w = 0; w < nw; ++w) Q_w[w] = r[w].output.lateral_N;
  const Vector u_full2 = FullStatic(*s, s_w, P_w, &Q_w);
  const double err2 = (u_modal - u_full2).lpNorm<Eigen::Infinity>() / u_full2.lpNorm<Eigen::Infinity>();
  const int mid_uy_l = s->assembled.Equation(NodeId(kLeftLine, kMidNode), st::kUy);
  const int mid_uy_r = s->assembled.Equation(NodeId(kRightLine, kMidNode), st::kUy);
  std::printf("with lateral loads Q (%.2f N per wheel): max |u_modal - u_full| / max |u_full| %.3g over all DOFs; "
              "mid-span uy coupled left %.6g right %.6g m, full model %.6g / %.6g m\n",
              Q_w[0], err2, u_modal[mid_uy_l], u_modal[mid_uy_r], u_full2[mid_uy_l], u_full2[mid_uy_r]);
  EXPECT_LT(err2, 1e-6);
  const double mid_l = u_modal[s->mid_uz_left], mid_r = u_modal[s->mid_uz_right];
  const double cf_l = ClosedFormMid(0, s_w, P_w), cf_r = ClosedFormMid(1, s_w, P_w);
  std::printf("static deflection (vertical plane): max |u_modal - u_full| %.3g m of max |u_full| %.4g m (rel %.3g); "
              "largest lateral rail displacement %.3g m\n",
              err_v, max_v, err_v / max_v, lat);
  std::printf("mid-span uz: coupled left %.9g right %.9g m, full model %.9g m, closed form %.9g / %.9g m\n",
              mid_l, mid_r, u_full[s->mid_uz_left], cf_l, cf_r);
  EXPECT_LT(err_v / max_v, 1e-6);
  EXPECT_NEAR(mid_l / cf_l, 1.0, 1e-6);
  EXPECT_NEAR(mid_r / cf_r, 1.0, 1e-6);

  // 4: action = reaction. the structure's static nodal forces K u (u = phi_s eta_s, the
  // coupled state) resolved vertically: the wheels push down with the car's weight.
  const Vector ku = s->assembled.stiffness * u_modal;
  double fz = 0.0;
  for (int eq = 0; eq < s->assembled.size(); ++eq)
    if (s->assembled.full_dof[eq] % st::kDofsPerNode == st::kUz) fz += ku[eq];
  std::printf("action = reaction: vertical resultant of K u on the structure %.9g N, -weight %.9g N, rel %.3g\n",
              fz, -W, std::abs(fz / -W - 1.0));
  EXPECT_NEAR(fz / -W, 1.0, 1e-6);
  std::printf("runtime %.2f s\n", Seconds(t0));
}


IntegratorConfig ExactConfig(double dt) {
  IntegratorConfig c;
  c.method = "exact";
  c.dt_s = dt;
  c.exact.force_rtol = 1e-8;
  return c;
}

IntegratorConfig NewmarkConfig(double dt) {
  IntegratorConfig c;
  c.method = "newmark";
  c.dt_s = dt;
  c.newmark.force_rtol = 1e-8;  // the contact Jacobian is by differences
  return c;
}

IntegratorStats RunCoupled(const coupled::TrainOnStructure& t, const IntegratorConfig& cfg, double t_end,
                    double every, const std::function<void(const State&)>& each) {
  State s = t.InitialState(0.0, cfg.dt_s);
  auto integ = MakeIntegrator(cfg);
  integ->Initialize(*t.system, s);
  RunOnGrid(*integ, s, WholeSteps(t_end, cfg.dt_s, "t_end"), WholeSteps(every, cfg.dt_s, "every"), each,
            nullptr);
  return integ->stats();
}

// 2: a slow crossing (5 m/s) is quasi-static: at every sample the mid-span deflection is
// the full model's static one for the wheel loads of that instant at the wheels' stations.
// the car is on the beams (clear of the 2.5 m transitions) for the whole run.
TEST(TrainOnStructure, SlowCrossingIsQuasiStatic) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = MakeStructure(-1, 0.02);
  const double V = 5.0, x_front0 = 27.5, t_end = 3.0;
  const coupled::TrainOnStructure t = Build(*s, V, x_front0);
  const int nw = t.contact->num_wheels();
  std::vector<contact::WheelReading> r;
  std::vector<coupled::RailUnderWheel> rails;
  double worst = 0.0, worst_cf = 0.0, peak = 0.0, worst_x = 0.0;
  int samples = 0;
  const IntegratorStats stats = RunCoupled(t, ExactConfig(kSlowDt), t_end, 0.5, [&](const State& x) {
    t.Read(x, r, &rails);
    std::vector<double> s_w(nw), P_w(nw);
    for (int w = 0; w < nw; ++w) {
      const double xw = x_front0 + t.train.wheelsets[w / 2].x_rel_front_m + V * x.time();
      worst_x = std::max(worst_x, std::abs(rails[w].x_m - xw));
      EXPECT_EQ(rails[w].weight, 1.0);
      s_w[w] = rails[w].s_m;
      P_w[w] = r[w].output.q_z;
    }
    const Vector u = t.StructureQ(x.q);
    const Vector u_full = FullStatic(*s, s_w, P_w);
    for (int side = 0; side < 2; ++side) {
      const int eq = side == 0 ? s->mid_uz_left : s->mid_uz_right;
      const double cf = ClosedFormMid(side, s_w, P_w);
      peak = std::max(peak, std::abs(u_full[eq]));
      worst = std::max(worst, std::abs(u[eq] - u_full[eq]));
      worst_cf = std::max(worst_cf, std::abs(u_full[eq] - cf));
      if (side == 0)
        std::printf("t %.2f s  front x %.2f m  loads %.0f..%.0f N  mid uz coupled %.6g m  static %.6g m  closed form %.6g m  diff %.3g%%\n",
                    x.time(), x_front0 + V * x.time(), *std::min_element(P_w.begin(), P_w.end()),
                    *std::max_element(P_w.begin(), P_w.end()), u[eq], u_full[eq], cf,
                    100.0 * (u[eq] - u_full[eq]) / std::abs(u_full[eq]));
    }
    ++samples;
  });
  std::printf("slow crossing: %d samples, largest |coupled - static| %.3g m of peak %.4g m (%.3g%%); "
              "|full - closed form| %.3g m; wheel x error %.3g m; %lld steps, %lld iterations, max residual %.3g N; runtime %.2f s\n",
              samples, worst, peak, 100.0 * worst / peak, worst_cf, worst_x, static_cast<long long>(stats.steps),
              static_cast<long long>(stats.iterations), stats.max_residual, Seconds(t0));
  EXPECT_EQ(samples, 7);
  EXPECT_LT(worst_x, 1e-9);
  EXPECT_LT(worst_cf, 1e-9 * peak);
  EXPECT_LT(worst, kQuasiStaticTol * peak);
}

// 3: a fast crossing (50 m/s) by the exact scheme against Newmark on the same coupled
// system (the structure's lowest 20 modes here, to keep Newmark's dense Jacobian small).
TEST(TrainOnStructure, FastCrossingExactAgainstNewmark) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = MakeStructure(20, 0.02);
  const double V = 50.0, x_front0 = 27.5, t_end = 0.35, every = 1e-3;
  std::vector<double> hist[2];
  IntegratorStats stats[2];
  for (int k = 0; k < 2; ++k) {
    const coupled::TrainOnStructure t = Build(*s, V, x_front0);
    const Eigen::RowVectorXd row = t.phi_s.row(s->mid_uz_left);
    const IntegratorConfig cfg = k == 0 ? ExactConfig(1e-4) : NewmarkConfig(1e-4);
    stats[k] = RunCoupled(t, cfg, t_end, every, [&](const State& x) { hist[k].push_back(row.dot(x.q.tail(t.n_s))); });
  }
  ASSERT_EQ(hist[0].size(), hist[1].size());
  double diff = 0.0, peak = 0.0, lo = 0.0, hi = -1.0;
  for (size_t i = 0; i < hist[0].size(); ++i) {
    diff = std::max(diff, std::abs(hist[0][i] - hist[1][i]));
    peak = std::max(peak, std::abs(hist[1][i]));
    lo = std::min(lo, hist[1][i]);
    hi = std::max(hi, hist[1][i]);
  }
  std::printf("fast crossing, mid-span uz over %zu samples: exact vs Newmark largest diff %.3g m of peak %.4g m (%.3g%%); "
              "range %.5g .. %.5g m; exact %lld it, Newmark %lld it; runtime %.2f s\n",
              hist[0].size(), diff, peak, 100.0 * diff / peak, lo, hi,
              static_cast<long long>(stats[0].iterations), static_cast<long long>(stats[1].iterations), Seconds(t0));
  EXPECT_LT(diff, 1e-4 * peak);
}

// two coupled cars (50 m) at rest on the 50 m beams, no transition: the 16 static wheel
// loads carry the two cars' weight, and the beams' deflection is the full model's static
// solution for those loads.
TEST(TrainOnStructure, TwoCarsAtRestAgainstWeightAndFullModel) {
  const auto s = MakeStructure(-1, 0.0);
  const coupled::TrainOnStructure t = Build(*s, 0.0, 49.0, 2, 0.0);
  const int nw = t.contact->num_wheels();
  ASSERT_EQ(nw, 16);
  const double W = t.train.total_mass_kg * train::kGravity_m_s2;
  double sum = 0.0;
  for (double p : t.static_wheel_load_N) sum += p;
  std::printf("two cars: sum of 16 wheel loads %.9g N, weight %.9g N, rel. error %.3g\n", sum, W,
              std::abs(sum / W - 1.0));
  EXPECT_NEAR(sum / W, 1.0, 1e-9);
  std::vector<double> s_w;
  for (int w = 0; w < nw; ++w) s_w.push_back(t.rail->WheelX(w, 0.0));
  // the wheels' lateral forces too: at rest there is no creep, but the tread's contact angle
  // gives each wheel's normal force a lateral component
  std::vector<contact::WheelReading> r;
  t.contact->Read(0.0, t.x_static, Vector::Zero(t.x_static.size()), nullptr, r);
  std::vector<double> q_w;
  for (const auto& x : r) q_w.push_back(x.output.lateral_N);
  const Vector u_full = FullStatic(*s, s_w, t.static_wheel_load_N, &q_w);
  const Vector u = t.StructureQ(t.x_static);
  const double err = (u - u_full).cwiseAbs().maxCoeff() / u_full.cwiseAbs().maxCoeff();
  std::printf("two cars: structure deflection against the full model, rel. error %.3g\n", err);
  EXPECT_LT(err, 1e-6);
}

// a car entering from the approach: at t = 0 every wheel is on the rigid approach (x < 0),
// so the static loads are those of rigid track (W / 8 each: the car is symmetric) and the
// structure is undeflected; once it has run onto the beam, the beam carries it.
TEST(TrainOnStructure, EntersFromTheApproach) {
  const auto s = MakeStructure(60, 0.02);
  const coupled::TrainOnStructure t = Build(*s, 50.0, -1.0);
  const double W = t.train.total_mass_kg * train::kGravity_m_s2;
  EXPECT_LT(WorstW8(t.static_wheel_load_N, W), 1e-9);
  EXPECT_EQ(t.StructureQ(t.x_static).cwiseAbs().maxCoeff(), 0.0);
  // 0.7 s at 50 m/s: the front reaches 34 m, the whole car is on the beam
  ExactModalOptions eo;
  eo.force_rtol = 1e-8;
  ExactModal ex(eo);
  State st = t.InitialState(0.0, 1e-4);
  ex.Initialize(*t.system, st);
  ex.AdvanceTo(st, 7000);
  std::vector<contact::WheelReading> r;
  std::vector<coupled::RailUnderWheel> rails;
  t.Read(st, r, &rails);
  double on = 0.0, load = 0.0;
  for (size_t w = 0; w < r.size(); ++w) {
    on += rails[w].weight;
    load += r[w].output.vertical_N;
  }
  std::printf("entered: sum of r(s) over the wheels %.3f (8 on the structure), wheel loads %.6g N "
              "(weight %.6g N), mid-span deflection %.3g m\n",
              on, load, W, t.StructureQ(st.q)[s->mid_uz_left]);
  EXPECT_DOUBLE_EQ(on, 8.0);
  EXPECT_LT(t.StructureQ(st.q)[s->mid_uz_left], -1e-3);  // the beam carries the car
  EXPECT_NEAR(load / W, 1.0, 0.1);                        // dynamic, within 10 %
}


// ---------------------------------------------------------------------------------------
// N identical blocks end to end (train_on_structure.h "blocks").

// the seed's sine along y from t = 0 (5.4 m/s^2, 1 Hz).
coupled::GroundInput Sine(double scale = 1.0) {
  return {1, [scale](double t) {
            return t < 5.0 ? scale * kA_sine * std::sin(2 * std::numbers::pi * t) : 0.0;
          }};
}

coupled::TrainOnStructureOptions BlockOptions(int blocks, double dt, bool share = true,
                                              double shaking = 1.0) {
  coupled::TrainOnStructureOptions o;
  o.blocks = blocks;
  o.grid_dt_s = dt;
  o.share_free_block = share;
  if (shaking > 0.0) o.ground.push_back(Sine(shaking));
  return o;
}

// a run by the scenario's integrator (the copies between grid steps).
IntegratorStats RunBlocks(const coupled::TrainOnStructure& t, const IntegratorConfig& cfg, double t_end,
                          double every, const std::function<void(const State&)>& each) {
  State s = t.InitialState(0.0, cfg.dt_s);
  auto integ = MakeScenarioIntegrator(cfg, t);
  integ->Initialize(*t.system, s);
  RunOnGrid(*integ, s, WholeSteps(t_end, cfg.dt_s, "t_end"), WholeSteps(every, cfg.dt_s, "every"), each,
            nullptr);
  return integ->stats();
}

// u'' + 2 zeta w u' + w^2 u = -G A sin(W t) from rest (Chopra (2012) §3.2, as in
// test_structure_study.cpp): u(t).
double SineResponse(double w, double zeta, double gamma, double t) {
  const double big_w = 2 * std::numbers::pi, r = big_w / w;
  const double wd = w * std::sqrt(1 - zeta * zeta), p = -gamma * kA_sine / (w * w);
  const double den = std::pow(1 - r * r, 2) + std::pow(2 * zeta * r, 2);
  const double c = p * (1 - r * r) / den, d = -p * 2 * zeta * r / den;
  const double e2 = -d, e1 = (zeta * w * e2 - c * big_w) / wd;
  return std::exp(-zeta * w * t) * (e1 * std::sin(wd * t) + e2 * std::cos(wd * t)) + c * std::sin(big_w * t) +
         d * std::cos(big_w * t);
}

// (a) identity: 3 blocks, the car on block 1 only (its front stops 3.75 m short of the
// joint's blend), shaken: the train and block 1 respond as on the single block, to the
// iteration's tolerance (the other blocks' modes enter only its max |p| scale). (b) the
// free block, which no wheel touches, against the closed-form modal response to the sine
// (modal damping, each mode an oscillator driven by -Gamma_i ug''): the exact scheme at
// m = 1 errs by the chord of the load, (W h)^2 / 8 = 2e-7 of it at h = 2e-4 s.
TEST(TrainOnBlocks, OnTheFirstBlockAsOnOneBlockAndTheFreeBlockInClosedForm) {
  const auto t0 = std::chrono::steady_clock::now();
  const double zeta = 0.02, dt = 2e-4, V = 50.0, x_front0 = 27.5, t_end = 0.35;
  const auto s = MakeStructure(20, zeta);
  IntegratorConfig cfg = ExactConfig(dt);
  cfg.exact.force_rtol = 1e-10;  // tighter stagnates at round-off (contact forces ~1e5 N)
  coupled::TrainOnStructureOptions one;
  one.ground.push_back(Sine());
  const coupled::TrainOnStructure t1 = Build(*s, V, x_front0, 1, 2.5, one);
  const coupled::TrainOnStructure t3 = Build(*s, V, x_front0, 1, 2.5, BlockOptions(3, dt));
  ASSERT_EQ(t1.groups, 1);
  ASSERT_TRUE(t3.schedule.has_free_block);
  ASSERT_EQ(t3.schedule.slot[0], 0);
  std::printf("3 blocks: %d slots + the free block, %d coordinates (1 block: %d)\n", t3.schedule.slots,
              t3.system->size(), t1.system->size());
  std::vector<Vector> q1, q3, blk1, blk3;
  std::vector<double> free_mid, times;
  RunBlocks(t1, cfg, t_end, 5e-3, [&](const State& x) {
    q1.push_back(t1.TrainQ(x.q));
    blk1.push_back(t1.GroupQ(x.q, 0));
  });
  const int eq_uy = s->assembled.Equation(NodeId(kLeftLine, kMidNode), st::kUy);
  RunBlocks(t3, cfg, t_end, 5e-3, [&](const State& x) {
    q3.push_back(t3.TrainQ(x.q));
    blk3.push_back(t3.GroupQ(x.q, 0));
    free_mid.push_back(t3.GroupQ(x.q, t3.FreeGroup())[eq_uy]);
    times.push_back(x.time());
  });
  ASSERT_EQ(q1.size(), q3.size());
  double dq = 0, pq = 0, db = 0, pb = 0;
  for (size_t i = 0; i < q1.size(); ++i) {
    dq = std::max(dq, (q1[i] - q3[i]).cwiseAbs().maxCoeff());
    pq = std::max(pq, q1[i].cwiseAbs().maxCoeff());
    db = std::max(db, (blk1[i] - blk3[i]).cwiseAbs().maxCoeff());
    pb = std::max(pb, blk1[i].cwiseAbs().maxCoeff());
  }
  // the free block in closed form: u = sum_i phi_i u_i(t), Gamma_i = phi_i^T M iota_y
  const Vector gamma = s->side.modes.shapes.transpose() * (s->assembled.mass * s->assembled.TranslationInfluence().col(1));
  const Vector omega = s->side.modes.omega();
  double df = 0, pf = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    double u = 0;
    for (int m = 0; m < omega.size(); ++m)
      u += s->side.modes.shapes(eq_uy, m) * SineResponse(omega[m], zeta, gamma[m], times[i]);
    df = std::max(df, std::abs(u - free_mid[i]));
    pf = std::max(pf, std::abs(u));
  }
  std::printf("on block 1 of 3 vs one block: train q max diff %.3g of %.3g, block 1 u max diff %.3g of %.3g; "
              "free block mid-span uy vs closed form %.3g of %.3g m; runtime %.2f s\n",
              dq, pq, db, pb, df, pf, Seconds(t0));
  // the fixed point stops within 1e-10 of max |p|; the end state's error from it is of that
  // order relative to the step's forcing, and it does not grow over 1750 steps beyond 1e-7
  EXPECT_LT(dq, 1e-7 * pq);
  EXPECT_LT(db, 1e-7 * pb);
  EXPECT_LT(df, 1e-5 * pf);
}

// (c) action = reaction over blocks: the car at rest centred on block 2 of 3: the wheel
// loads carry its weight, block 2 deflects as the single block with the car at the same
// place on it (all modes: the full model's statics), blocks 1 and 3 have no slot (no
// wheel reaches them) and the free block is at rest. then the car over the joint of
// blocks 1 and 2: the loads still carry the weight, and the two blocks' vertical
// reactions K u add up to it.
TEST(TrainOnBlocks, AtRestOnTheSecondBlockAndOverAJoint) {
  const auto t0 = std::chrono::steady_clock::now();
  // 5 m elements: all 80 modes kept (the statics of the model exact; the checks hold for
  // any mesh), so that the static Newton's dense coupled Jacobian stays small
  const auto s = MakeStructure(-1, 0.0, 1.0, 10);
  const coupled::TrainOnStructure one = Build(*s, 0.0, 0.5 * kLength + 12.5);
  const coupled::TrainOnStructure three =
      Build(*s, 0.0, kLength + 0.5 * kLength + 12.5, 1, 2.5, BlockOptions(3, 1e-3, true, 0.0));
  ASSERT_EQ(three.schedule.slot[0], -1);
  ASSERT_EQ(three.schedule.slot[1], 0);
  ASSERT_EQ(three.schedule.slot[2], -1);
  const double W = three.train.total_mass_kg * train::kGravity_m_s2;
  double sum = 0;
  for (double p : three.static_wheel_load_N) sum += p;
  const Vector u1 = one.StructureQ(one.x_static), u2 = three.GroupQ(three.x_static, 0);
  const double err = (u2 - u1).cwiseAbs().maxCoeff() / u1.cwiseAbs().maxCoeff();
  const double free = three.GroupQ(three.x_static, three.FreeGroup()).cwiseAbs().maxCoeff();
  std::printf("at rest on block 2 of 3: sum of wheel loads / weight - 1 = %.3g; block 2 vs one block max rel diff %.3g; "
              "free block |u| %.3g m\n", sum / W - 1.0, err, free);
  EXPECT_NEAR(sum / W, 1.0, 1e-9);
  EXPECT_LT(err, 1e-9);
  EXPECT_EQ(free, 0.0);

  // over the joint at x = 50 m: the car's centre on it
  const coupled::TrainOnStructure joint =
      Build(*s, 0.0, kLength + 12.5, 1, 2.5, BlockOptions(3, 1e-3, true, 0.0));
  ASSERT_GE(joint.schedule.slot[0], 0);
  ASSERT_GE(joint.schedule.slot[1], 0);
  double sum_j = 0, fz = 0;
  for (double p : joint.static_wheel_load_N) sum_j += p;
  for (int k = 0; k < 2; ++k) {
    const Vector ku = s->assembled.stiffness * joint.GroupQ(joint.x_static, joint.schedule.slot[k]);
    for (int eq = 0; eq < s->assembled.size(); ++eq)
      if (s->assembled.full_dof[eq] % st::kDofsPerNode == st::kUz) fz += ku[eq];
  }
  std::printf("over the joint: sum of wheel loads / weight - 1 = %.3g; vertical K u of blocks 1 + 2 / -weight - 1 = %.3g; "
              "runtime %.2f s\n", sum_j / W - 1.0, fz / -W - 1.0, Seconds(t0));
  EXPECT_NEAR(sum_j / W, 1.0, 1e-9);
  EXPECT_NEAR(fz / -W, 1.0, 1e-6);
}

// a hysteretic spring to ground at the left line's mid-span, lateral: k1 5e7 N/m (about
// the beam's own 48 EI / L^3 = 5.8e7), yield at 3e5 N (6 mm), k2 5e6 N/m. the sine's
// ~30 mm lateral mid-span response yields it.
void AddHinge(st::Model& m, double yield_N = 3e5) {
  st::NonlinearSpring sp;
  sp.id = 1;
  sp.node_i = NodeId(kLeftLine, kMidNode);
  sp.dof = st::kUy;
  sp.law = st::NonlinearSpring::Law::kHysteretic;
  sp.stiffness_N_per_m = 5e7;
  sp.yield_force_N = yield_N;
  sp.post_yield_stiffness_N_per_m = 5e6;
  m.nonlinear_springs.push_back(sp);
}

// (b) the shortcut against the direct model: 4 blocks with a hysteretic spring in each
// (yield at 1e5 N), shaken, the car crossing all of them at 100 m/s. the free block's copy
// (its state and its springs' history) must give what every block integrated from t = 0
// gives: the train, and every block while it holds a slot. the sine at a fifth of the
// seed's (1.08 m/s^2): at 5.4 m/s^2 the car's flanges strike the rails, and the run is
// sensitive to round-off: measured, the train's q of the two runs part from 1e-16 at
// 0.3 s to 1e-9 at 0.7 s (growth ~40 / s) and to 4e-4 of its peak by 1.4 s, each joint
// crossing (a kink of the rail, see the header) adding a jump. here they agree to
// round-off (measured 1e-15 of the peak), so 1e-12.
constexpr double kShaking = 0.2;
TEST(TrainOnBlocks, FreeBlockCopiesEqualTheDirectModelWithHystereticSprings) {
  const auto t0 = std::chrono::steady_clock::now();
  auto s = MakeStructure(10, 0.02);
  AddHinge(s->model, 1e5);
  const double dt = 2e-4, V = 100.0, x_front0 = 27.5, t_end = 1.6;
  IntegratorConfig cfg = ExactConfig(dt);
  cfg.exact.force_rtol = 1e-10;
  // the springs' events not located: the direct model's left-behind blocks yield at their
  // own times, and a located event splits the step for the whole system. that changes
  // the discretisation by O(h^2) (measured: 1e-8 of the train's q), not the model;
  // without it both runs commit the plastic path at the same grid points.
  cfg.exact.locate_events = false;
  const coupled::TrainOnStructure a = Build(*s, V, x_front0, 1, 2.5, BlockOptions(4, dt, true, kShaking));
  const coupled::TrainOnStructure b = Build(*s, V, x_front0, 1, 2.5, BlockOptions(4, dt, false, kShaking));
  int copies = 0;
  for (char c : a.schedule.copied) copies += c;
  std::printf("4 blocks: shortcut %d slots (%d copies), %d coordinates; direct %d coordinates\n", a.schedule.slots,
              copies, a.system->size(), b.system->size());
  ASSERT_GE(copies, 1);
  ASSERT_EQ(a.n_springs, 1);
  std::vector<State> sa, sb;
  RunBlocks(a, cfg, t_end, 0.01, [&](const State& x) { sa.push_back(x); });
  RunBlocks(b, cfg, t_end, 0.01, [&](const State& x) { sb.push_back(x); });
  ASSERT_EQ(sa.size(), sb.size());
  double dq = 0, pq = 0, du = 0, pu = 0, dp = 0, pp = 0;
  int compared = 0;
  for (size_t i = 0; i < sa.size(); ++i) {
    dq = std::max(dq, (a.TrainQ(sa[i].q) - b.TrainQ(sb[i].q)).cwiseAbs().maxCoeff());
    pq = std::max(pq, b.TrainQ(sb[i].q).cwiseAbs().maxCoeff());
    for (int k = 0; k < 4; ++k) {
      const int slot = a.schedule.slot[k];
      if (slot < 0 || sa[i].n < a.schedule.from[k] || sa[i].n > a.schedule.to[k]) continue;
      const Vector ua = a.GroupQ(sa[i].q, slot), ub = b.GroupQ(sb[i].q, b.schedule.slot[k]);
      du = std::max(du, (ua - ub).cwiseAbs().maxCoeff());
      pu = std::max(pu, ub.cwiseAbs().maxCoeff());
      // the spring's plastic deformation (history[0] of its group's spring)
      const double ha = sa[i].history[a.spring_history[slot].first];
      const double hb = sb[i].history[b.spring_history[b.schedule.slot[k]].first];
      dp = std::max(dp, std::abs(ha - hb));
      pp = std::max(pp, std::abs(hb));
      ++compared;
    }
  }
  std::printf("shortcut vs direct over %zu samples (%d block samples): train q %.3g of %.3g; blocks' u %.3g of %.3g m; "
              "plastic deformation %.3g of %.3g m; runtime %.2f s\n",
              sa.size(), compared, dq, pq, du, pu, dp, pp, Seconds(t0));
  EXPECT_GT(pp, 1e-3) << "the springs yield";
  EXPECT_LT(dq, 1e-12 * pq);
  EXPECT_LT(du, 1e-12 * pu);
  EXPECT_LT(dp, 1e-12 * pp);
}

// §5: the structure's nonlinear springs in the coupled run. the beams with the hysteretic
// spring, the car far away on the rigid approach (at rest), shaken: the coupled run (all
// modes, exact scheme, its events located) against the full model by Newmark (average
// acceleration) with the spring on the physical DOFs: the structure study's "reduction":
// "none" path (BuildSpringTerms, SupportExcitation -M iota ug''). no linear damping in
// either, so the two are the same equations. Newmark's period error (w h)^2 / 12 at the
// first lateral mode (2.4 Hz, h = 2e-4 s) is 3e-7; its plastic path is taken at the grid
// (onsets and reversals within a step, not located): a step's worth of plastic
// deformation, ~ v h k1 / (k1 + H) over the 30 mm peak, bounds that at ~1e-3; measured
// 2e-5 (the plastic excursions are few and slow at 1 Hz), so 2e-4 here.
TEST(TrainOnBlocks, HystereticSpringCoupledAgainstTheFullModelByNewmark) {
  const auto t0 = std::chrono::steady_clock::now();
  auto s = MakeStructure(-1, 0.0);
  AddHinge(s->model);
  const double dt = 2e-4, t_end = 2.0;
  coupled::TrainOnStructureOptions o;
  o.ground.push_back(Sine());
  const coupled::TrainOnStructure c = Build(*s, 0.0, -200.0, 1, 2.5, o);
  ASSERT_EQ(c.n_springs, 1);
  const int eq = s->assembled.Equation(NodeId(kLeftLine, kMidNode), st::kUy);
  std::vector<double> uc, un;
  double plastic = 0.0;
  IntegratorConfig cfg = ExactConfig(dt);
  cfg.exact.force_rtol = 1e-10;
  RunBlocks(c, cfg, t_end, 0.01, [&](const State& x) {
    uc.push_back(c.StructureQ(x.q)[eq]);
    plastic = x.history[c.spring_history[0].first];
  });
  // the full model
  SecondOrderSystem full(s->assembled.mass, s->assembled.damping, s->assembled.stiffness);
  full.AddForceTerm(std::make_shared<SupportExcitation>(
      -(s->assembled.mass * s->assembled.TranslationInfluence().col(1)), Sine().acceleration_m_s2));
  for (auto& t : st::BuildSpringTerms(s->model, s->assembled)) full.AddForceTerm(t);
  State x = MakeState(full.size(), 0.0, dt);
  auto nm = MakeIntegrator(NewmarkConfig(dt));
  nm->Initialize(full, x);
  RunOnGrid(*nm, x, WholeSteps(t_end, dt, "t_end"), WholeSteps(0.01, dt, "every"),
            [&](const State& y) { un.push_back(y.q[eq]); }, nullptr);
  ASSERT_EQ(uc.size(), un.size());
  double d = 0, p = 0;
  for (size_t i = 0; i < uc.size(); ++i) {
    d = std::max(d, std::abs(uc[i] - un[i]));
    p = std::max(p, std::abs(un[i]));
  }
  std::printf("hysteretic spring: coupled (exact, %d modes) vs full model Newmark: mid-span uy max diff %.3g of peak %.4g m "
              "(%.3g%%); plastic deformation at the end %.4g m; runtime %.2f s\n",
              c.n_s, d, p, 100 * d / p, plastic, Seconds(t0));
  EXPECT_GT(std::abs(plastic), 1e-3) << "the spring yields";
  EXPECT_LT(d, 2e-4 * p);
}
}  // namespace
}  // namespace rq
