#include "core/coupled/train_on_structure.h"

#include <algorithm>
#include <sstream>

#include "core/force_terms.h"
#include "core/static_equilibrium.h"
#include "core/train/train_modes.h"
#include "core/verify.h"

namespace rq::coupled {
namespace {

int RailLineIndex(const structure::Model& m, int id, const char* which) {
  for (size_t i = 0; i < m.rail_lines.size(); ++i)
    if (m.rail_lines[i].id == id) return static_cast<int>(i);
  std::ostringstream os;
  os << "the " << which << " rail: the structure has no rail line " << id << " (it has";
  for (const structure::RailLine& r : m.rail_lines) os << " " << r.id << " \"" << r.name << "\"";
  os << ")";
  throw InputError(os.str());
}

}  // namespace

double TrainOnStructure::GroundAcceleration(double t, int axis) const {
  double a = 0.0;
  for (const GroundInput& g : ground)
    if (g.axis == axis) a += g.acceleration_m_s2(t);
  return a;
}

State TrainOnStructure::InitialState(double t0, double h) const {
  State s = MakeState(system->size(), t0, h);
  s.q = x_static;
  return s;
}

void TrainOnStructure::Read(const State& s, std::vector<contact::WheelReading>& out,
                            std::vector<RailUnderWheel>* rails) const {
  const double* h = s.history.size() > 0 ? s.history.data() + coupling_history_offset : nullptr;
  coupling->Read(s.time(), s.q, s.v, h, out, rails);
}

TrainOnStructure BuildTrainOnStructure(train::Train train,
                                       std::shared_ptr<const contact::WheelRail> wheel,
                                       const StructureSide& st,
                                       const TrainOnStructureOptions& options) {
  RQ_VERIFY(wheel != nullptr, "no wheel model");
  RQ_VERIFY(st.model && st.assembled, "no structure");
  const int n_s = st.modes.size();
  RQ_VERIFY(n_s >= 1, "the structure needs at least one mode");
  RQ_VERIFY(st.damping.rows() == n_s && st.damping.cols() == n_s,
            "the structure's modal damping is " << st.damping.rows() << " x " << st.damping.cols()
                                                << ", expected " << n_s << " x " << n_s);
  CheckWheelFitsTrain(train, *wheel);
  for (const GroundInput& g : options.ground)
    RQ_VERIFY(g.axis == 1 || g.axis == 2, "ground motion along y (1) or z (2), got axis " << g.axis);

  TrainOnStructure out;
  out.ground = options.ground;
  // --- the train's modes, padded to the coupled coordinates ----------------------------
  const int n_t = options.train_modes > 0 ? std::min(options.train_modes, train.n_dof) : train.n_dof;
  train::TrainModes tm = train::SolveTrainModes(train, n_t);
  for (int i = 0; i < tm.n_rigid_body && i < n_t; ++i) tm.modes.omega_squared[i] = 0.0;
  const int n = n_t + n_s;
  modal::Modes padded;
  padded.omega_squared.resize(n);
  padded.omega_squared << tm.modes.omega_squared, st.modes.omega_squared;
  padded.shapes = Matrix::Zero(train.n_dof, n);
  padded.shapes.leftCols(n_t) = tm.modes.shapes;
  SecondOrderSystem train_part = train::ReduceTrain(train, padded, options.gravity);
  // C~ = blockdiag(phi_t^T C_t phi_t, C~_s)
  Triplets ct;
  {
    const SparseMatrix& c = train_part.damping();
    for (int k = 0; k < c.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(c, k); it; ++it)
        if (it.row() < n_t && it.col() < n_t) ct.emplace_back(it.row(), it.col(), it.value());
    for (int k = 0; k < st.damping.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(st.damping, k); it; ++it)
        ct.emplace_back(n_t + it.row(), n_t + it.col(), it.value());
  }
  SparseMatrix c_all(n, n);
  c_all.setFromTriplets(ct.begin(), ct.end());
  auto sys = std::make_unique<SecondOrderSystem>(SecondOrderSystem::Modal(padded.omega_squared, c_all));
  for (const auto& term : train_part.force_terms()) sys->AddForceTerm(term);

  // --- the coupling --------------------------------------------------------------------
  out.wheels = std::make_shared<contact::TrackContact>(WheelsetDofsOf(train), wheel, wheel,
                                                       train.speed_m_s);
  StructureRails rails;
  {
    const int li = RailLineIndex(*st.model, options.left_rail_line, "left");
    const int ri = RailLineIndex(*st.model, options.right_rail_line, "right");
    const structure::RailLineMap left(*st.model, *st.assembled, st.model->rail_lines[li].id);
    const structure::RailLineMap right(*st.model, *st.assembled, st.model->rail_lines[ri].id);
    rails.left = std::make_shared<structure::RailLineModalMap>(left, st.modes.shapes);
    rails.right = std::make_shared<structure::RailLineModalMap>(right, st.modes.shapes);
    // both lines start at the same x (the builder's rails run side by side)
    const double x_left = left.Position(0.0, 0.0, 0.0).x(), x_right = right.Position(0.0, 0.0, 0.0).x();
    if (std::abs(x_left - x_right) > 1e-6)
      throw InputError("the left and right rail lines start at different x (" +
                       std::to_string(x_left) + " and " + std::to_string(x_right) + " m)");
    rails.x_line0_m = x_left;
  }
  rails.contact_z_m = options.contact_z_m;
  rails.transition_m = options.transition_m;
  std::vector<double> x_rel;
  for (const train::WheelsetInfo& w : train.wheelsets) x_rel.push_back(w.x_rel_front_m);
  out.coupling = std::make_shared<TrainStructureContact>(out.wheels, tm.modes.shapes, n_s, rails,
                                                         options.x_front0_m, x_rel);
  sys->AddForceTerm(out.coupling);

  // --- static state of train on structure ----------------------------------------------
  StaticOptions so;
  Vector x0 = Vector::Zero(n);
  {
    // every body 0.1 mm down, so that Hertz contact has a tangent
    Vector q0 = Vector::Zero(train.n_dof);
    for (const train::BodyRef& b : train.bodies) q0[b.first_dof + 1] = -1e-4;
    x0.head(n_t) = tm.modes.shapes.transpose() * (train.mass * q0);
  }
  const StaticResult sr = SolveStaticEquilibrium(*sys, so, x0);
  out.x_static = sr.q;
  out.static_iterations = sr.iterations;
  out.static_residual_N = sr.residual_norm;
  {
    std::vector<contact::WheelReading> r;
    out.coupling->Read(0.0, sr.q, Vector::Zero(n), nullptr, r, nullptr);
    for (const auto& w : r) out.static_wheel_load_N.push_back(w.output.vertical_N);
  }

  // --- ground motion on both ---------------------------------------------------------
  const Matrix iota_s = st.assembled->TranslationInfluence();
  for (const GroundInput& g : options.ground) {
    Vector iota_t = Vector::Zero(train.n_dof);
    for (const train::BodyRef& b : train.bodies) iota_t[b.first_dof + (g.axis == 1 ? 0 : 1)] = 1.0;
    Vector pattern(n);
    pattern.head(n_t) = -(tm.modes.shapes.transpose() * (train.mass * iota_t));
    pattern.tail(n_s) = -(st.modes.shapes.transpose() * (st.assembled->mass * iota_s.col(g.axis)));
    sys->AddForceTerm(std::make_shared<SupportExcitation>(pattern, g.acceleration_m_s2));
  }
  out.coupling_history_offset = 0;
  {
    int offset = 0;
    for (const auto& t : sys->force_terms()) {
      if (t.get() == out.coupling.get()) break;
      offset += t->HistorySize();
    }
    out.coupling_history_offset = offset;
  }
  out.phi_t = tm.modes.shapes;
  out.phi_s = st.modes.shapes;
  out.n_t = n_t;
  out.n_s = n_s;
  out.n_rigid_train_modes = tm.n_rigid_body;
  out.system = std::move(sys);
  out.train = std::move(train);
  return out;
}

}  // namespace rq::coupled
