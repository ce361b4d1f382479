#include "core/coupled/train_on_structure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/force_terms.h"
#include "core/static_equilibrium.h"
#include "core/structure/spring_terms.h"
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

// the blocks' slots (see BlockSchedule): block k is within the wheels' reach while a
// wheel is on u in [k L - j0, (k + 1) L + j1] (j = T/2 at a joint, 0 at the outer ends);
// it holds a slot from one grid step before the front wheelset can reach it to one after
// the last one has left. a slot freed by a block that the train has left goes to the next
// block, copied from the free block; a slot opened later holds its first block from t = 0
// (it is untouched until then, so the same). greedy in the order of the blocks (the order
// the train meets them), which takes the least number of slots for intervals.
BlockSchedule ScheduleBlocks(const TrainOnStructureOptions& o, double length, double x_line0,
                             double speed, double xr_front, double xr_rear) {
  BlockSchedule b;
  b.blocks = o.blocks;
  b.length_m = length;
  b.grid_dt_s = o.grid_dt_s;
  b.slot.assign(o.blocks, -1);
  b.from.assign(o.blocks, 0);
  b.to.assign(o.blocks, std::numeric_limits<int64_t>::max());
  b.copied.assign(o.blocks, 0);
  b.has_free_block = o.blocks > 1;
  if (o.blocks == 1) {
    b.slot[0] = 0;
    return b;
  }
  const double h = o.grid_dt_s, half = 0.5 * o.transition_m;
  const double front0 = o.x_front0_m + xr_front - x_line0, rear0 = o.x_front0_m + xr_rear - x_line0;
  const auto step = [h](double t, bool up) {
    const double n = up ? std::ceil(t / h) : std::floor(t / h);
    return n >= 9e18 ? std::numeric_limits<int64_t>::max() : static_cast<int64_t>(n);
  };
  std::vector<int64_t> slot_to;  // per slot: the last grid point of its block
  for (int k = 0; k < o.blocks; ++k) {
    if (!o.share_free_block) {
      b.slot[k] = k;
      slot_to.push_back(b.to[k]);
      continue;
    }
    const double lo = k * length - (k > 0 ? half : 0.0);
    const double hi = (k + 1) * length + (k < o.blocks - 1 ? half : 0.0);
    double t_in = 0.0, t_out = 0.0;
    if (speed > 0.0) {
      t_in = (lo - front0) / speed;
      t_out = (hi - rear0) / speed;
      if (t_out < 0.0) continue;  // behind the train at t = 0
    } else {
      if (front0 < lo || rear0 > hi) continue;  // at rest elsewhere
      t_out = std::numeric_limits<double>::infinity();
    }
    const int64_t from = std::max<int64_t>(0, step(t_in, false) - 1);
    const int64_t to =
        std::isfinite(t_out) ? step(t_out, true) + 1 : std::numeric_limits<int64_t>::max();
    int slot = -1;
    if (from > 0)
      for (size_t j = 0; j < slot_to.size(); ++j)
        if (slot_to[j] <= from) {
          slot = static_cast<int>(j);
          break;
        }
    if (slot >= 0) {
      b.copied[k] = 1;
      b.from[k] = from;
      slot_to[slot] = to;
    } else {
      slot = static_cast<int>(slot_to.size());
      slot_to.push_back(to);
      b.from[k] = 0;
    }
    b.slot[k] = slot;
    b.to[k] = to;
  }
  b.slots = std::max<int>(1, static_cast<int>(slot_to.size()));
  return b;
}

}  // namespace

int64_t TrainOnStructure::NextBlockCopy(int64_t n) const {
  int64_t next = std::numeric_limits<int64_t>::max();
  for (int k = 0; k < schedule.blocks; ++k)
    if (schedule.copied[k] && schedule.from[k] > n) next = std::min(next, schedule.from[k]);
  return next;
}

int64_t TrainOnStructure::NextBlockCopy(int64_t n, double t0, double h) const {
  int64_t next = std::numeric_limits<int64_t>::max();
  for (int k = 0; k < schedule.blocks; ++k) {
    if (!schedule.copied[k]) continue;
    const double t_copy = static_cast<double>(schedule.from[k]) * schedule.grid_dt_s;
    const int64_t m = std::llround((t_copy - t0) / h);
    if (m > n) next = std::min(next, m);
  }
  return next;
}

int TrainOnStructure::CopyFreeBlock(State& s) const {
  int copies = 0;
  const int free = FreeGroup();
  for (int k = 0; k < schedule.blocks; ++k) {
    // the copy falls on the grid step nearest its scheduled time (on the schedule's own
    // grid, t0 = 0: the step from[k] itself; a run on a finer grid from a later t0, as the
    // time-step study does, copies at the step nearest that time)
    const double t_copy = static_cast<double>(schedule.from[k]) * schedule.grid_dt_s;
    if (!schedule.copied[k] || std::abs(s.time() - t_copy) > 0.5 * s.h) continue;
    RQ_VERIFY(free >= 0, "a block copy without a free block");
    const int dst = GroupOffset(schedule.slot[k]), src = GroupOffset(free);
    for (Vector* x : {&s.q, &s.v, &s.a, &s.q_lo, &s.v_lo})
      if (x->size() == system->size()) x->segment(dst, n_s) = x->segment(src, n_s);
    if (s.history.size() == system->HistorySize()) {
      const auto [hd, nd] = spring_history[schedule.slot[k]];
      const auto [hs, ns] = spring_history[free];
      RQ_VERIFY(nd == ns, "the groups' spring histories differ in size");
      s.history.segment(hd, nd) = s.history.segment(hs, ns);
    }
    ++copies;
  }
  return copies;
}

double TrainOnStructure::GroundAcceleration(double t, int axis) const {
  double a = 0.0;
  for (const GroundInput& g : ground)
    if (g.axis == axis) a += g.acceleration_m_s2(t);
  return a;
}

State TrainOnStructure::InitialState(double t0, double h) const {
  if (FreeGroup() >= 0 && NextBlockCopy(0) < std::numeric_limits<int64_t>::max() &&
      (t0 != 0.0 || std::abs(h - schedule.grid_dt_s) > 1e-12 * schedule.grid_dt_s)) {
    std::ostringstream os;
    os << "the blocks' copies are scheduled on a grid of " << schedule.grid_dt_s
       << " s from t = 0; the run asks for " << h << " s from " << t0 << " s";
    throw InputError(os.str());
  }
  State s = MakeState(system->size(), t0, h);
  s.q = x_static;
  return s;
}

void TrainOnStructure::Read(const State& s, std::vector<contact::WheelReading>& out,
                            std::vector<RailUnderWheel>* rails) const {
  const double* h = s.history.size() > 0 ? s.history.data() + contact_history_offset : nullptr;
  contact->Read(s.time(), s.q, s.v, h, out);
  if (!rails) return;
  rails->resize(out.size());
  for (int w = 0; w < static_cast<int>(out.size()); ++w)
    (*rails)[w] = rail->Under(w, s.time(), s.q, s.v);
}

namespace {

// the rails of one block: the left and right rail lines' modal maps, which start at one x
StructureRails BlockRails(const StructureSide& st, const TrainOnStructureOptions& options) {
  StructureRails rails;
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
  return rails;
}

// the modal maps of the structure's nonlinear springs in one block, over n coordinates
// (BuildModalSpringTerms' projection, its refusals)
std::vector<DeformationMap> ModalSpringMaps(const StructureSide& st, int n) {
  const int n_s = st.modes.size();
  std::vector<DeformationMap> modal;
  for (const structure::NonlinearSpring& sp : st.model->nonlinear_springs) {
    const DeformationMap full = structure::SpringDeformationMap(sp, *st.assembled);
    DeformationMap m;
    m.size = n;
    for (int j = 0; j < n_s; ++j) {
      double w = 0.0;
      for (size_t k = 0; k < full.index.size(); ++k)
        w += st.modes.shapes(full.index[k], j) * full.weight[k];
      if (w != 0.0) {
        m.index.push_back(j);
        m.weight.push_back(w);
      }
    }
    if (m.index.empty()) {
      std::ostringstream os;
      os << "nonlinear spring " << sp.id
         << ": no retained structure mode deforms it (phi^T g = 0 for all " << n_s << " modes)";
      throw InputError(os.str());
    }
    modal.push_back(std::move(m));
  }
  return modal;
}

// where the contact's history and each group's springs' history start in the state
void LocateHistories(const SecondOrderSystem& sys,
                     const std::vector<std::vector<const ForceTerm*>>& spring_terms, TrainOnStructure& out) {
  const int groups = static_cast<int>(spring_terms.size());
  out.contact_history_offset = 0;
  out.spring_history.assign(groups, {0, 0});
  int offset = 0;
  for (const auto& t : sys.force_terms()) {
    if (t.get() == out.contact.get()) out.contact_history_offset = offset;
    for (int g = 0; g < groups; ++g)
      for (const ForceTerm* sp : spring_terms[g])
        if (sp == t.get()) {
          if (out.spring_history[g].second == 0) out.spring_history[g].first = offset;
          RQ_VERIFY(out.spring_history[g].first + out.spring_history[g].second == offset,
                    "a group's springs' history is not contiguous");
          out.spring_history[g].second += t->HistorySize();
        }
    offset += t->HistorySize();
  }
}

}  // namespace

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
  if (options.blocks < 1)
    throw InputError("blocks: expected a number of blocks >= 1, got " +
                     std::to_string(options.blocks));
  if (options.blocks > 1 && !(options.grid_dt_s > 0.0))
    throw InputError("blocks > 1 need the run's grid step (grid_dt_s > 0)");

  TrainOnStructure out;
  out.ground = options.ground;
  // --- the rails of one block, and the blocks' slots -----------------------------------
  StructureRails rails = BlockRails(st, options);
  rails.contact_z_m = options.contact_z_m;
  rails.transition_m = options.transition_m;
  std::vector<double> x_rel;
  for (const train::WheelsetInfo& w : train.wheelsets) x_rel.push_back(w.x_rel_front_m);
  {
    const double length = std::min(rails.left->length_m(), rails.right->length_m());
    if (options.blocks > 1 && std::abs(rails.left->length_m() - rails.right->length_m()) > 1e-6)
      throw InputError("blocks end to end need rail lines of one length (the left is " +
                       std::to_string(rails.left->length_m()) + " m, the right " +
                       std::to_string(rails.right->length_m()) + " m)");
    out.schedule = ScheduleBlocks(options, length, rails.x_line0_m, train.speed_m_s,
                                  *std::max_element(x_rel.begin(), x_rel.end()),
                                  *std::min_element(x_rel.begin(), x_rel.end()));
  }
  out.groups = out.schedule.slots + (out.schedule.has_free_block ? 1 : 0);
  const int groups = out.groups;

  // --- the train's modes, padded to the coupled coordinates ----------------------------
  const int n_t = options.train_modes > 0 ? std::min(options.train_modes, train.n_dof) : train.n_dof;
  train::TrainModes tm = train::SolveTrainModes(train, n_t);
  for (int i = 0; i < tm.n_rigid_body && i < n_t; ++i) tm.modes.omega_squared[i] = 0.0;
  const int n = n_t + groups * n_s;
  modal::Modes padded;
  padded.omega_squared.resize(n);
  padded.omega_squared.head(n_t) = tm.modes.omega_squared;
  for (int g = 0; g < groups; ++g)
    padded.omega_squared.segment(n_t + g * n_s, n_s) = st.modes.omega_squared;
  padded.shapes = Matrix::Zero(train.n_dof, n);
  padded.shapes.leftCols(n_t) = tm.modes.shapes;
  SecondOrderSystem train_part = train::ReduceTrain(train, padded, options.gravity);
  // C~ = blockdiag(phi_t^T C_t phi_t, C~_s, ..., C~_s)
  Triplets ct;
  {
    const SparseMatrix& c = train_part.damping();
    for (int k = 0; k < c.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(c, k); it; ++it)
        if (it.row() < n_t && it.col() < n_t) ct.emplace_back(it.row(), it.col(), it.value());
    for (int g = 0; g < groups; ++g)
      for (int k = 0; k < st.damping.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(st.damping, k); it; ++it)
          ct.emplace_back(n_t + g * n_s + it.row(), n_t + g * n_s + it.col(), it.value());
  }
  SparseMatrix c_all(n, n);
  c_all.setFromTriplets(ct.begin(), ct.end());
  auto sys = std::make_unique<SecondOrderSystem>(SecondOrderSystem::Modal(padded.omega_squared, c_all));
  for (const auto& term : train_part.force_terms()) sys->AddForceTerm(term);

  // --- the coupling --------------------------------------------------------------------
  if (options.blocks > 1) {
    for (int k = 0; k < options.blocks; ++k)
      rails.block_offset.push_back(out.schedule.slot[k] >= 0 ? n_t + out.schedule.slot[k] * n_s
                                                             : -1);
    rails.n_coordinates = n;
  }
  out.rail = std::make_shared<StructureRail>(n_s, rails, options.x_front0_m, x_rel,
                                             train.speed_m_s, n_t);
  out.contact = std::make_shared<contact::WheelRailContact>(
      WheelsetDofsOf(train), wheel, wheel, train.speed_m_s, out.rail, tm.modes.shapes);
  sys->AddForceTerm(out.contact);

  // --- the structure's nonlinear springs, in every group (phi_s^T g, spring_terms.h) ---
  std::vector<std::vector<const ForceTerm*>> spring_terms(groups);
  out.n_springs = static_cast<int>(st.model->nonlinear_springs.size());
  if (out.n_springs > 0) {
    const std::vector<DeformationMap> modal = ModalSpringMaps(st, n);
    for (int g = 0; g < groups; ++g)
      for (size_t e = 0; e < modal.size(); ++e) {
        DeformationMap m = modal[e];
        for (int& i : m.index) i += n_t + g * n_s;
        auto term = structure::MakeSpringTerm(st.model->nonlinear_springs[e], std::move(m));
        spring_terms[g].push_back(term.get());
        sys->AddForceTerm(term);
      }
  }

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
    out.contact->Read(0.0, sr.q, Vector::Zero(n), nullptr, r);
    for (const auto& w : r) out.static_wheel_load_N.push_back(w.output.vertical_N);
  }

  // --- ground motion on both ---------------------------------------------------------
  const Matrix iota_s = st.assembled->TranslationInfluence();
  for (const GroundInput& g : options.ground) {
    Vector iota_t = Vector::Zero(train.n_dof);
    for (const train::BodyRef& b : train.bodies) iota_t[b.first_dof + (g.axis == 1 ? 0 : 1)] = 1.0;
    Vector pattern(n);
    pattern.head(n_t) = -(tm.modes.shapes.transpose() * (train.mass * iota_t));
    const Vector block = -(st.modes.shapes.transpose() * (st.assembled->mass * iota_s.col(g.axis)));
    for (int k = 0; k < groups; ++k) pattern.segment(n_t + k * n_s, n_s) = block;
    sys->AddForceTerm(std::make_shared<SupportExcitation>(pattern, g.acceleration_m_s2));
  }
  LocateHistories(*sys, spring_terms, out);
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
