#include "studies/scenario_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/contact/wheel_events.h"
#include "core/coupled/wheel_statistics.h"
#include "core/modal/mode_selection.h"
#include "core/modal/modal_reduction.h"
#include "core/structure/assembly.h"
#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/io/model_file.h"
#include "studies/io/limits.h"
#include "studies/output/plot_script.h"
#include "solvers/state_jumps.h"
#include "studies/output/recorder.h"
#include "studies/run_loop.h"
#include "studies/io/train_file.h"
#include "studies/io/viaduct_file.h"
#include "studies/io/wheel_rail_file.h"
#include "studies/output/vtk_series.h"
#include "studies/structure_reduction.h"
#include "studies/wheel_summary.h"

namespace rq {
namespace st = structure;
namespace {

int DofOf(JsonObject& o, const std::string& key) {
  return st::DofIndex(o.Choice(key, st::DofNameList()));
}

// the study's "structure": a viaduct file and its track, or a model file and its rail
// lines; the reduction and damping; the rails, blocks and the recorded pier.
void ParseScenarioStructure(JsonObject& str, const std::string& source, ScenarioStudy& s) {
  if (str.Has("viaduct") == str.Has("model"))
    str.Fail("viaduct", "exactly one of \"viaduct\" (a viaduct file) and \"model\" (a model file)");
  if (str.Has("viaduct")) {
    s.viaduct_file = PathRelativeTo(source, str.String("viaduct"));
    const long long t = str.Integer("track", 1);
    if (t < 1) str.Fail("track", "a track number >= 1");
    s.track = static_cast<int>(t);
  } else {
    s.model_file = PathRelativeTo(source, str.String("model"));
    s.left_rail_line = static_cast<int>(str.RequiredInteger("left_rail_line"));
    s.right_rail_line = static_cast<int>(str.RequiredInteger("right_rail_line"));
  }
  // both optional: every mode up to 30 Hz, 5 % Rayleigh damping at the first mode and 30 Hz
  const StructureReductionRules rules{.reduction_required = false,
                                      .none_allowed = false,
                                      .reduction = s.reduction,
                                      .damping = s.damping,
                                      .zeta = 0.05,
                                      .f1_hz = 0.0,
                                      .f2_hz = 30.0};
  s.reduction = ParseStructureReduction(str, rules);
  s.damping = ParseStructureDamping(str, rules, s.reduction);
  s.rail_head_above_axis_m = str.NonNegativeNumber("rail_head_above_axis_m", 0.094);
  s.transition_m = str.NonNegativeNumber("transition_m", 2.5);
  {
    const long long b = str.Integer("blocks", 1);
    if (b < 1 || b > 100000) str.Fail("blocks", "a number of blocks from 1 to 100000");
    s.blocks = static_cast<int>(b);
  }
  s.middle_pier_top = str.String("middle_pier_top", "");
  str.Finish();
}

}  // namespace

ScenarioStudy ParseScenarioStudy(const nlohmann::json& root, const std::string& source) {
  JsonObject top(root, source, "");
  ScenarioStudy s;
  s.source = source;
  top.Choice("study", {"scenario"});
  s.train_file = PathRelativeTo(source, top.String("train"));
  if (top.Has("speed_km_h")) {
    s.speed_m_s = top.NonNegativeNumber("speed_km_h", 0.0) / 3.6;
    CheckSpeed(s.speed_m_s, source + ": /speed_km_h", 3.6);
  }
  {
    JsonObject start = top.Object("start");
    s.front_x_m = start.Number("front_x_m");
    start.Finish();
  }
  {
    JsonObject str = top.Object("structure");
    ParseScenarioStructure(str, source, s);
  }
  s.wheel_rail = ParseWheelRailSetup(top, source);
  if (auto g = top.OptionalObject("ground_motion")) {
    s.ground = ParseGroundMotion(*g, source);
    for (const GroundMotionComponentDescription& c : s.ground->components)
      if (c.axis == 0)
        throw InputError(source + ": /ground_motion: direction \"x\" is not available (the train's x "
                         "is locked by its constant speed); use \"y\" or \"z\"");
  }
  if (top.Has("train_reduction") && root["train_reduction"].is_string()) {
    top.Choice("train_reduction", {"all"});
  } else if (auto r = top.OptionalObject("train_reduction")) {
    const long long n = r->RequiredInteger("modes");
    if (n < 1) r->Fail("modes", "a number of modes >= 1");
    s.train_modes = static_cast<int>(n);
    r->Finish();
  }
  {
    JsonObject integ = top.Object("integrator");
    s.integrator = ParseIntegratorConfig(integ);
  }
  s.t_end_s = top.PositiveNumber("t_end_s");
  if (auto out = top.OptionalObject("output")) {
    s.every_s = out->PositiveNumber("every_s", 0.0);
    s.vtk_every_s = out->NonNegativeNumber("vtk_every_s", 0.05);
    s.vtk_scale = out->PositiveNumber("vtk_scale", 1.0);
    out->Finish();
  }
  for (JsonObject& r : top.ObjectArray("record", false)) {
    const std::string g = r.String("group");
    s.groups.emplace_back(g, DofOf(r, "dof"));
    r.Finish();
  }
  top.Finish();
  const double grid = s.integrator.fixed_grid() ? s.integrator.dt_s : 0.0;
  s.every_s = OutputInterval(s.t_end_s, s.every_s, grid, 4000, source);
  if (s.vtk_every_s > 0.0) {
    const double k = s.vtk_every_s / s.every_s;
    if (std::abs(k - std::round(k)) > 1e-9 * k || std::round(k) < 1)
      throw InputError(source + ": /output/vtk_every_s: expected a whole multiple of every_s (" +
                       std::to_string(s.every_s) + " s), got " + std::to_string(s.vtk_every_s));
  }
  return s;
}

ScenarioInputs LoadScenarioInputs(const ScenarioStudy& study) {
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioInputs in;
  // a file's own message, after the study file and the JSON path that named it
  const auto named = [&](const std::string& path, const auto& read) {
    try {
      return read();
    } catch (const InputError& e) {
      throw InputError(study.source + ": " + path + ": " + e.what());
    }
  };
  train::TrainParameters tp =
      named("/train", [&] { return train::ReadTrainFile(study.train_file); });
  if (study.speed_m_s >= 0.0) tp.speed_m_s = study.speed_m_s;
  in.train = train::BuildTrain(tp);
  in.left_rail_line = study.left_rail_line;
  in.right_rail_line = study.right_rail_line;
  if (!study.viaduct_file.empty()) {
    st::Viaduct v = named("/structure/viaduct", [&] {
      try {
        return st::BuildViaduct(ReadViaductFile(study.viaduct_file));
      } catch (const InputError& e) {
        if (std::string(e.what()).rfind(study.viaduct_file, 0) == 0) throw;
        throw InputError(study.viaduct_file + ": /viaduct: " + e.what());
      }
    });
    const int n_tracks = static_cast<int>(v.groups.rail_lines.size() / 2);
    if (study.track > n_tracks)
      throw InputError(study.source + ": /structure/track: expected 1.." + std::to_string(n_tracks) +
                       " (the viaduct's tracks), got " + std::to_string(study.track));
    in.right_rail_line = v.groups.rail_lines[2 * (study.track - 1)];
    in.left_rail_line = v.groups.rail_lines[2 * (study.track - 1) + 1];
    in.model = std::move(v.model);
    in.viaduct = std::move(v.groups);
  } else {
    in.model = named("/structure/model", [&] { return ReadModelFile(study.model_file); });
    for (const auto& [key, id] : {std::pair<const char*, int>{"left_rail_line", study.left_rail_line},
                                  {"right_rail_line", study.right_rail_line}}) {
      std::string ids;
      bool known = false;
      for (const st::RailLine& r : in.model.rail_lines) {
        known = known || r.id == id;
        ids += (ids.empty() ? "" : ", ") + std::to_string(r.id);
      }
      if (!known)
        throw InputError(study.source + ": /structure/" + key + ": expected a rail line of " +
                         study.model_file + " (" + (ids.empty() ? "it has none" : ids) + "), got " +
                         std::to_string(id));
    }
  }
  if (study.ground) in.ground = LoadGroundMotion(*study.ground);

  // recorded channels: the study's groups, or the middle pier's top and base
  std::vector<std::pair<std::string, int>> groups = study.groups;
  in.middle_pier_top_group = study.middle_pier_top;
  if (in.middle_pier_top_group.empty() && in.viaduct) {
    const int n_spans = static_cast<int>(in.viaduct->frame_x_m.size()) - 1;
    in.middle_pier_top_group = "pier_" + std::to_string(n_spans / 2 + 1) + "_top";
  }
  if (groups.empty() && !in.middle_pier_top_group.empty()) {
    groups.emplace_back(in.middle_pier_top_group, 1);
    const std::string base = in.middle_pier_top_group.substr(0, in.middle_pier_top_group.size() - 4) + "_base";
    for (const auto& g : in.model.groups)
      if (g.name == base) groups.emplace_back(base, 1);
  }
  const auto group = [&](const std::string& name, const std::string& path) {
    return named(path, [&] { return in.model.Group(name); });
  };
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto& [g, dof] = groups[k];
    const std::string path =
        study.groups.empty() ? "/structure/middle_pier_top" : "/record/" + std::to_string(k) + "/group";
    for (int node : group(g, path).nodes)
      in.channels.push_back({g + "_node" + std::to_string(node) + "_" + st::DofName(dof), node, dof});
  }
  if (!in.middle_pier_top_group.empty())
    in.middle_pier_top_nodes = group(in.middle_pier_top_group, "/structure/middle_pier_top").nodes;
  in.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return in;
}

ScenarioModel BuildScenario(const ScenarioStudy& study, bool quiet) {
  return BuildScenario(study, LoadScenarioInputs(study), quiet);
}

ScenarioModel BuildScenario(const ScenarioStudy& study, ScenarioInputs in, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioModel out;
  train::Train tr = std::move(in.train);
  const int left = in.left_rail_line, right = in.right_rail_line;
  out.model = std::move(in.model);
  out.viaduct = std::move(in.viaduct);
  out.channels = std::move(in.channels);
  out.middle_pier_top_group = std::move(in.middle_pier_top_group);
  out.middle_pier_top_nodes = std::move(in.middle_pier_top_nodes);
  try {
    out.assembled = std::make_unique<st::AssembledStructure>(st::Assemble(out.model));
  } catch (const InputError& e) {  // the assembly's checks know neither file nor path
    throw InputError(study.source + ": /structure: " + e.what());
  }
  const st::AssembledStructure& s = *out.assembled;
  if (!quiet) std::cerr << "railquake: structure " << s.size() << " free DOFs; modes ...\n";
  coupled::StructureSide side;
  side.model = &out.model;
  side.assembled = out.assembled.get();
  side.modes = SolveStructureModes(study.reduction, s, study.source, "/structure/reduction", quiet);
  const Vector f_hz = side.modes.frequency_hz();
  out.structure_frequencies_hz.assign(f_hz.data(), f_hz.data() + f_hz.size());
  out.transverse_mass_fraction =
      modal::ComputeParticipation(side.modes, s.mass, s.TranslationInfluence()).fraction[1];
  side.damping =
      ReduceStructure(side.modes, study.damping, s.damping, study.source, "/structure/damping")
          .damping();
  coupled::TrainOnStructureOptions opt;
  for (const GroundMotionComponent& c : in.ground) opt.ground.push_back({c.axis, c.acceleration_m_s2});
  opt.train_modes = study.train_modes;
  opt.x_front0_m = study.front_x_m;
  opt.left_rail_line = left;
  opt.right_rail_line = right;
  opt.contact_z_m = study.rail_head_above_axis_m;
  opt.transition_m = study.transition_m;
  opt.blocks = study.blocks;
  opt.grid_dt_s = study.integrator.fixed_grid() ? study.integrator.dt_s : study.every_s;
  if (!quiet)
    std::cerr << "railquake: " << side.modes.size() << " structure modes (" << f_hz[0] << " .. "
              << f_hz[f_hz.size() - 1] << " Hz); static state of train on structure ...\n";
  const auto wheel = contact::BuildWheelRail(study.wheel_rail);
  out.coupled = coupled::BuildTrainOnStructure(std::move(tr), wheel, side, opt);

  out.setup_s =
      in.load_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::unique_ptr<Integrator> MakeScenarioIntegrator(const IntegratorConfig& config,
                                                   const coupled::TrainOnStructure& model) {
  auto inner = MakeIntegrator(config);
  if (model.NextBlockCopy(0) == std::numeric_limits<int64_t>::max()) return inner;
  const coupled::TrainOnStructure* m = &model;
  return std::make_unique<JumpingIntegrator>(
      std::move(inner), [m](int64_t n) { return m->NextBlockCopy(n); },
      [m](State& s) { m->CopyFreeBlock(s); });
}

namespace {

// summary.json's set-up part: the files, the train, the structure's modes, the static
// state, when the train is on the structure and the blocks.
nlohmann::json SetupSummary(const ScenarioStudy& study, const ScenarioModel& sm) {
  const coupled::TrainOnStructure& sys = sm.coupled;
  const train::Train& train = sys.train;
  nlohmann::json summary;
  summary["study"] = "scenario";
  summary["train_file"] = study.train_file;
  summary["structure_file"] = study.viaduct_file.empty() ? study.model_file : study.viaduct_file;
  summary["cars"] = train.cars.size();
  summary["speed_km_h"] = train.speed_m_s * 3.6;
  summary["integrator"] = study.integrator.Label();
  summary["dt_s"] = study.integrator.dt_s;
  summary["train_modes"] = sys.n_t;
  summary["structure_modes"] = sys.n_s;
  summary["structure_nonlinear_springs"] = sys.n_springs;
  summary["structure_free_dofs"] = sm.assembled->size();
  summary["structure_frequencies_hz"] = sm.structure_frequencies_hz;
  summary["structure_transverse_mass_fraction"] = sm.transverse_mass_fraction;
  const contact::WheelRailParameters& wp = sys.contact->wheel_model(0).parameters();
  summary["criteria"] = {{"u_d1_m", wp.u_d1_m}, {"u_d2_m", wp.u_d2_m}};
  {
    double total = 0.0;
    for (double p : sys.static_wheel_load_N) total += p;
    summary["static"] = {{"wheel_loads_N", sys.static_wheel_load_N},
                         {"sum_N", total},
                         {"train_weight_N", train.total_mass_kg * 9.80665},
                         {"newton_iterations", sys.static_iterations},
                         {"residual_N", sys.static_residual_N}};
  }
  {
    // when the leading and the last wheelset are on the structure
    const auto& rails = sys.rail->rails();
    const double len = sys.schedule.blocks * rails.left->length_m(), v = train.speed_m_s;
    const double x_first = study.front_x_m + train.wheelsets.front().x_rel_front_m;
    const double x_last = study.front_x_m + train.wheelsets.back().x_rel_front_m;
    nlohmann::json on = {{"structure_from_x_m", rails.x_line0_m},
                         {"structure_to_x_m", rails.x_line0_m + len}};
    if (v > 0) {
      on["first_wheelset_enters_s"] = (rails.x_line0_m - x_first) / v;
      on["last_wheelset_leaves_s"] = (rails.x_line0_m + len - x_last) / v;
    }
    summary["train_on_structure"] = on;
    const coupled::BlockSchedule& b = sys.schedule;
    summary["blocks"] = {{"blocks", b.blocks},
                         {"block_length_m", rails.left->length_m()},
                         {"slots", b.slots},
                         {"free_block", b.has_free_block},
                         {"recorded_block", b.has_free_block ? "free" : "1"}};
  }
  return summary;
}

// (n_channels x n_s): recorded channel k = row k . structure modal coordinates.
Matrix ChannelRows(const ScenarioModel& sm) {
  const coupled::TrainOnStructure& sys = sm.coupled;
  Matrix rows(static_cast<int>(sm.channels.size()), sys.n_s);
  for (size_t k = 0; k < sm.channels.size(); ++k)
    rows.row(static_cast<int>(k)) =
        Vector(sm.assembled->DisplacementMap(sm.channels[k].node, sm.channels[k].dof))
            .transpose() *
        sys.phi_s;
  return rows;
}

// (middle pier top nodes x n_s): the nodes' lateral (uy) displacement.
Matrix PierTopRows(const ScenarioModel& sm) {
  const coupled::TrainOnStructure& sys = sm.coupled;
  Matrix pier_rows(static_cast<int>(sm.middle_pier_top_nodes.size()), sys.n_s);
  for (size_t k = 0; k < sm.middle_pier_top_nodes.size(); ++k)
    pier_rows.row(static_cast<int>(k)) =
        Vector(sm.assembled->DisplacementMap(sm.middle_pier_top_nodes[k], 1)).transpose() *
        sys.phi_s;
  return pier_rows;
}

// history.csv's columns (in the order on_sample writes them).
void AddScenarioColumns(HistoryChannels& h, const ScenarioModel& sm) {
  const contact::WheelRailContact& wheels = *sm.coupled.contact;
  for (const char* c : {"t_s", "ug_y_acc_m_s2", "ug_z_acc_m_s2"}) h.AddColumn(c);
  for (const ScenarioChannel& c : sm.channels) {
    h.AddColumn(c.label + "_d_m");
    h.AddColumn(c.label + "_a_abs_m_s2");
  }
  h.AddColumn("pier_top_max_ay_abs_m_s2");
  for (int w = 0; w < wheels.num_wheels(); ++w) {
    const std::string n = ColumnName(wheels.WheelName(w));
    h.AddColumn(n + "_x_m");
    h.AddColumn(n + "_on_structure", 6);
    h.AddColumn(n + "_rail_y_m");
    h.AddColumn(n + "_rail_z_m");
    AddWheelColumns(h, wheels.WheelName(w));
  }
  for (size_t c = 0; c < sm.coupled.train.cars.size(); ++c)
    for (const char* q : {"_body_y_m", "_body_roll_rad"})
      h.AddColumn(train::CarName(static_cast<int>(c)) + q);
  h.AddColumn("iterations_per_step", 4);
  h.AddColumn("max_residual_N", 4);
}

// the VTK series DIR/vtk/scenario.pvd: the structure's mesh moved by its node
// displacements and each car body as a 25 x 3.38 x 3.6 m box above the track.
class ScenarioVtk {
 public:
  ScenarioVtk(Recorder& rec, const ScenarioStudy& study, const ScenarioModel& sm)
      : study_(study),
        sm_(sm),
        writer_(rec.OpenVtk("vtk", "scenario", study.vtk_scale)),
        node_map_(sm.model, *sm.assembled),
        structure_mesh_(StructureMesh(sm.model)),
        y_track_(TrackCentreY()),
        z_rail_(sm.viaduct ? sm.viaduct->z_rail_m + study.rail_head_above_axis_m : 0.0) {}

  // the frame at time t of state x (q: the train's coordinates).
  void AddFrame(double t, const State& x, const Vector& q) {
    const train::Train& train = sm_.coupled.train;
    std::vector<VtkMesh> pieces{structure_mesh_};
    std::vector<Matrix> disp{node_map_.Apply(sm_.coupled.StructureQ(x.q))};
    for (size_t c = 0; c < train.cars.size(); ++c) {
      const train::CarInfo& car = train.cars[c];
      const double xc = study_.front_x_m + car.x_centre_m + train.speed_m_s * t;
      const Eigen::Vector3d centre(xc, y_track_ + q[car.body_dof[0]], z_rail_ + 2.0 + q[car.body_dof[1]]);
      pieces.push_back(BoxMesh("car" + std::to_string(c + 1), centre, q[car.body_dof[2]],
                               q[car.body_dof[3]], q[car.body_dof[4]], 25.0, 3.38, 3.6));
      disp.emplace_back();
    }
    writer_.AddFrame(t, pieces, disp);
  }
  int frames() const { return writer_.frames(); }
  size_t last_frame_bytes() const { return writer_.last_frame_bytes(); }

 private:
  // the viaduct track's centre y: the mean y of its two rail lines' first nodes (0 for a
  // model file).
  double TrackCentreY() const {
    if (!sm_.viaduct) return 0.0;
    double y = 0.0;
    int k = 0;
    for (const auto& r : sm_.model.rail_lines)
      if (r.id == sm_.viaduct->rail_lines[2 * (study_.track - 1)] ||
          r.id == sm_.viaduct->rail_lines[2 * (study_.track - 1) + 1]) {
        for (const auto& nd : sm_.model.nodes)
          if (nd.id == r.nodes.front()) {
            y += nd.x_m.y();
            ++k;
          }
      }
    return k > 0 ? y / k : 0.0;
  }

  const ScenarioStudy& study_;
  const ScenarioModel& sm_;
  VtkSeriesWriter& writer_;
  NodeDisplacementMap node_map_;
  VtkMesh structure_mesh_;
  double y_track_, z_rail_;
};

// history.csv's row at a sample, and the peaks over the samples: the ground, the recorded
// channels, the largest |absolute lateral acceleration| over the middle pier top's nodes
// (both also from 1 s after the shaking starts, past the start transient), the wheels,
// the car bodies and the coupling iterations per step since the last sample.
class ScenarioSamples {
 public:
  // rows, pier_rows: ChannelRows, PierTopRows; z_static: each wheel's static height.
  ScenarioSamples(const ScenarioModel& sm, Recorder& rec, const coupled::WheelStatistics& stats,
                  const std::vector<double>& z_static, Matrix rows, Matrix pier_rows)
      : sm_(sm),
        sys_(sm.coupled),
        h_(rec.history()),
        stats_(stats),
        z_static_(z_static),
        rows_(std::move(rows)),
        pier_rows_(std::move(pier_rows)),
        peak_ug_(rec.AddPeak()),
        peak_pier_(rec.AddPeak()),
        peak_ug_late_(rec.AddPeak()),
        peak_pier_late_(rec.AddPeak()) {}

  // writes the row of state x (readings, rails: the wheels at x; is: the integrator's
  // counts so far); returns the train's coordinates at x.
  Vector Write(const State& x, const std::vector<contact::WheelReading>& readings,
               const std::vector<coupled::RailUnderWheel>& rails, const IntegratorStats& is) {
    const double t = x.time();
    const double ug_y = sys_.GroundAcceleration(t, 1), ug_z = sys_.GroundAcceleration(t, 2);
    peak_ug_.Observe(t, ug_y);
    if (t_onset_ < 0.0 && ug_y != 0.0) t_onset_ = t;
    const bool late = t_onset_ >= 0.0 && t >= t_onset_ + 1.0;
    if (late) peak_ug_late_.Observe(t, ug_y);
    h_.Value(t);
    h_.Value(ug_y);
    h_.Value(ug_z);
    const auto xs = x.q.tail(sys_.n_s);
    const bool have_a = x.a.size() == x.q.size();
    for (size_t k = 0; k < sm_.channels.size(); ++k) {
      const int dof = sm_.channels[k].dof;
      const double d = rows_.row(static_cast<int>(k)).dot(xs);
      const double a = (have_a ? rows_.row(static_cast<int>(k)).dot(x.a.tail(sys_.n_s)) : 0.0) +
                       (dof == 1 ? ug_y : dof == 2 ? ug_z : 0.0);
      h_.Value(d);
      h_.Value(a);
    }
    // the largest |absolute lateral acceleration| over the middle pier top's nodes
    Peak pier(Peak::Kind::kMaxAbs);
    if (have_a)
      for (int k = 0; k < pier_rows_.rows(); ++k)
        pier.Observe(t, pier_rows_.row(k).dot(x.a.tail(sys_.n_s)) + ug_y, k);
    peak_pier_.Observe(t, pier.value(), pier.where());
    if (late) peak_pier_late_.Observe(t, pier.value(), pier.where());
    h_.Value(pier.value());
    for (int w = 0; w < sys_.contact->num_wheels(); ++w) {
      const coupled::RailUnderWheel& r = rails[w];
      for (double v : {r.x_m, r.weight, r.motion.lateral, r.motion.vertical}) h_.Value(v);
      AddWheelValues(h_, stats_, w, readings[w], readings[w].input.dz + r.motion.vertical - z_static_[w]);
    }
    const Vector q = sys_.TrainQ(x.q);
    for (const train::CarInfo& c : sys_.train.cars) {
      h_.Value(q[c.body_dof[0]]);
      h_.Value(q[c.body_dof[2]]);
    }
    const int64_t ds = is.steps - last_steps_, di = is.iterations - last_iterations_;
    h_.Value(ds > 0 ? static_cast<double>(di) / ds : 0.0);
    h_.Value(is.max_residual);
    h_.EndRow();
    last_steps_ = is.steps;
    last_iterations_ = is.iterations;
    return q;
  }

  // summary.json's "pier_top_accel_ratio": the pier top's peak over the ground's.
  void AddPeaks(nlohmann::json& summary) const {
    const double ug = peak_ug_.value(), ug_late = peak_ug_late_.value();
    summary["pier_top_accel_ratio"] = {
        {"value", ug > 0 ? peak_pier_.value() / ug : 0.0},
        {"group", sm_.middle_pier_top_group},
        {"peak_pier_top_m_s2", peak_pier_.value()},
        {"t_s", peak_pier_.t_s()},
        {"peak_ground_m_s2", ug},
        {"after_first_second",
         {{"value", ug_late > 0 ? peak_pier_late_.value() / ug_late : 0.0},
          {"from_t_s", t_onset_ >= 0.0 ? t_onset_ + 1.0 : 0.0}}}};
  }

 private:
  const ScenarioModel& sm_;
  const coupled::TrainOnStructure& sys_;
  HistoryChannels& h_;
  const coupled::WheelStatistics& stats_;
  const std::vector<double>& z_static_;
  const Matrix rows_, pier_rows_;
  Peak& peak_ug_;
  Peak& peak_pier_;
  Peak& peak_ug_late_;
  Peak& peak_pier_late_;
  double t_onset_ = -1.0;
  int64_t last_steps_ = 0, last_iterations_ = 0;
};

// summary.json's "iterations" and "coupling": the coupling iterations of the run.
void AddCouplingSummary(const IntegratorStats& is, const IntegratorConfig& config,
                        nlohmann::json& summary) {
  summary["iterations"] = is.iterations;
  summary["coupling"] = {
      {"iterations", is.iterations},
      {"mean_iterations_per_step", is.steps > 0 ? static_cast<double>(is.iterations) / is.steps : 0.0},
      {"max_iterations_in_step", is.max_iterations_in_step},
      {"step_halvings", is.rejected},
      {"max_final_residual_N", is.max_residual},
      {"force_rtol", config.exact.force_rtol},
      {"force_atol_N", config.exact.force_atol}};
}

// summary.json's "failure" of a run a step failed in: the wheel whose contact force
// changed most over the last sample interval, and every wheel at the last accepted step.
nlohmann::json FailureSummary(const StudyRun& run, const contact::WheelRailContact& wheels,
                              const std::vector<contact::WheelReading>& readings,
                              const std::vector<contact::WheelReading>& last_readings) {
  int worst = -1;
  double change = -1.0;
  for (int w = 0; w < wheels.num_wheels() && w < static_cast<int>(last_readings.size()); ++w) {
    const double c = std::abs(readings[w].output.vertical_N - last_readings[w].output.vertical_N) +
                     std::abs(readings[w].output.lateral_N - last_readings[w].output.lateral_N) +
                     std::abs(readings[w].output.guard_N - last_readings[w].output.guard_N);
    if (c > change) {
      change = c;
      worst = w;
    }
  }
  return {{"t_s", run.failure_t_s},
          {"message", run.failure},
          {"wheel", worst >= 0 ? wheels.WheelName(worst) : std::string("none")},
          {"wheel_force_change_N", change},
          // every wheel at the last accepted step (contact code: wheel_summary.h)
          {"wheels_at_last_step", WheelStates(wheels, readings)}};
}

nlohmann::json RunScenario(const ScenarioStudy& study, ScenarioInputs inputs, OutputStage& stage,
                           bool quiet) {
  ScenarioModel sm = BuildScenario(study, std::move(inputs), quiet);
  coupled::TrainOnStructure& sys = sm.coupled;
  const contact::WheelRailContact& wheels = *sys.contact;
  const int nw = wheels.num_wheels();

  nlohmann::json summary = SetupSummary(study, sm);

  // --- output maps -------------------------------------------------------------------
  Matrix rows = ChannelRows(sm);
  Matrix pier_rows = PierTopRows(sm);

  // --- run -----------------------------------------------------------------------------
  const bool fixed = study.integrator.fixed_grid();
  const double grid = fixed ? study.integrator.dt_s : study.every_s;
  const int64_t n_end = WholeSteps(study.t_end_s, grid, "t_end_s");
  const int64_t stride = fixed ? WholeSteps(study.every_s, grid, "output.every_s") : 1;
  const int64_t vtk_stride =
      study.vtk_every_s > 0.0 ? std::llround(study.vtk_every_s / study.every_s) : 0;
  State state = sys.InitialState(0.0, grid);
  auto integrator = MakeScenarioIntegrator(study.integrator, sys);

  coupled::WheelStatistics stats(wheels, sys.static_wheel_load_N);
  contact::WheelEventLog events(wheels);
  std::vector<contact::WheelReading> readings, last_readings;
  std::vector<coupled::RailUnderWheel> rails;
  std::vector<double> z_static(nw);
  {
    sys.Read(state, readings, &rails);
    for (int w = 0; w < nw; ++w) z_static[w] = readings[w].input.dz + rails[w].motion.vertical;
    std::vector<double> dz_static(nw);
    for (int w = 0; w < nw; ++w) dz_static[w] = readings[w].input.dz;
    stats.SetStaticHeights(dz_static);
  }
  // VTK: the structure and the car bodies
  Recorder rec(stage);
  std::optional<ScenarioVtk> vtk;
  if (vtk_stride > 0) vtk.emplace(rec, study, sm);

  HistoryChannels& h = rec.history();
  AddScenarioColumns(h, sm);
  rec.OpenHistory(n_end / stride + 1, study.source);
  ScenarioSamples samples(sm, rec, stats, z_static, std::move(rows), std::move(pier_rows));
  // events and peaks at every accepted step; history.csv at the output interval
  int64_t observed_n = -1;
  const auto on_step = [&](const State& x) {
    sys.Read(x, readings, &rails);
    stats.Observe(x.time(), readings);
    events.Observe(x.time(), readings);
    observed_n = x.n;
  };
  std::vector<contact::WheelReading> sample_readings;  // at the last sample
  const auto on_sample = [&](const State& x) {
    last_readings = sample_readings;
    if (x.n != observed_n) on_step(x);  // the start: on_step follows accepted steps only
    sample_readings = readings;
    const Vector q = samples.Write(x, readings, rails, integrator->stats());
    if (vtk && (h.rows() - 1) % vtk_stride == 0) {
      vtk->AddFrame(x.time(), x, q);
      if (vtk->frames() == 1) {
        // the series' size from its first frame, before any step: past --max-output-bytes
        // it is refused (exit 2, nothing kept) instead of filling the disk
        const double frames = static_cast<double>(n_end / stride / vtk_stride + 1);
        const double bytes = frames * static_cast<double>(vtk->last_frame_bytes());
        if (bytes > static_cast<double>(Limits().max_output_bytes))
          RefuseBeyondLimit(study.source + ": /output/vtk_every_s",
                            "a VTK series (" + std::to_string(static_cast<int64_t>(frames)) +
                                " frames of " + std::to_string(vtk->last_frame_bytes()) +
                                " bytes) of bytes",
                            bytes, static_cast<double>(Limits().max_output_bytes),
                            "--max-output-bytes");
      }
    }
  };
  const StudyRun run = RunStudy(*integrator, *sys.system, state, n_end, stride, on_sample,
                                "scenario " + study.integrator.Label(), quiet, on_step);
  h.Close();
  stats.Finish();
  RecordStudyRun(run, state, *integrator, summary);
  {
    int copied = 0;  // the blocks copied from the free block during the run
    for (int k = 0; k < sys.schedule.blocks; ++k)
      copied += sys.schedule.copied[k] && sys.schedule.from[k] <= state.n;
    summary["blocks"]["copied_from_free_block"] = copied;
  }
  AddCouplingSummary(integrator->stats(), study.integrator, summary);
  summary["simulated_s"] = state.time();
  summary["wall_per_simulated_s"] =
      state.time() > 0 ? summary["wall_s"].get<double>() / state.time() : 0.0;
  summary["setup_s"] = sm.setup_s;
  summary["samples"] = h.rows();
  samples.AddPeaks(summary);
  AddWheelMaxima(stats, wheels, summary);
  AddWheelEvents(events, grid, rec, summary);
  if (vtk) summary["vtk"] = {{"file", "vtk/scenario.pvd"}, {"frames", vtk->frames()}};
  if (!run.failure.empty())
    summary["failure"] = FailureSummary(run, wheels, readings, last_readings);
  rec.WriteSummary(summary);
  std::string why;
  if (RunPlotScript("plot_scenario.py", stage.stage(), &why) != 0 && !quiet)
    std::fprintf(stderr, "railquake: no scenario plots: %s\n", why.c_str());
  if (!run.failure.empty()) throw StepFailure(run.failure, run.failure_t_s, state.n);
  return summary;
}

class ParsedScenario : public ParsedStudy {
 public:
  ParsedScenario(ScenarioStudy study, ScenarioInputs inputs)
      : study_(std::move(study)), inputs_(std::move(inputs)) {}
  nlohmann::json Run(OutputStage& stage, bool quiet) override {
    // (Run moves what Parse read into the model it builds)
    RQ_VERIFY(!ran_, "a parsed study runs once");
    ran_ = true;
    return RunScenario(study_, std::move(inputs_), stage, quiet);
  }

 private:
  ScenarioStudy study_;
  ScenarioInputs inputs_;
  bool ran_ = false;
};

class ScenarioKind : public StudyKind {
 public:
  std::string Name() const override { return "scenario"; }
  std::string Description() const override {
    return "a train running over a structure during an earthquake (the seed's 6.2)";
  }
  std::unique_ptr<ParsedStudy> Parse(const nlohmann::json& root,
                                     const std::string& source) const override {
    ScenarioStudy study = ParseScenarioStudy(root, source);
    ScenarioInputs inputs = LoadScenarioInputs(study);
    return std::make_unique<ParsedScenario>(std::move(study), std::move(inputs));
  }
  std::vector<MetricInfo> Metrics() const override {
    std::vector<MetricInfo> m = WheelMetrics();
    m.insert(m.begin(),
             {{"pier_top_accel_ratio", "/pier_top_accel_ratio/value",
               "peak |absolute lateral acceleration| of the middle pier's top over the peak "
               "ground acceleration"},
              {"pier_top_accel_ratio_after_1s", "/pier_top_accel_ratio/after_first_second/value",
               "the same ratio from 1 s after the shaking starts (past the start transient)"}});
    m.push_back({"mean_iterations_per_step", "/coupling/mean_iterations_per_step",
                 "train-structure coupling iterations per step"});
    m.push_back({"max_final_residual_N", "/coupling/max_final_residual_N",
                 "largest unbalanced force left at the end of a step, N"});
    m.push_back({"wall_per_simulated_s", "/wall_per_simulated_s",
                 "wall seconds per simulated second"});
    return m;
  }
};

}  // namespace

const StudyKind& ScenarioStudyKind() {
  static const ScenarioKind kind;
  return kind;
}

nlohmann::json RunScenarioStudy(const nlohmann::json& root, const std::string& source,
                                OutputStage& stage, bool quiet) {
  return ScenarioStudyKind().Parse(root, source)->Run(stage, quiet);
}

}  // namespace rq
