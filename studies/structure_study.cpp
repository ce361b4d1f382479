#include "studies/structure_study.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <numbers>

#include "core/excitation/sine_wave.h"
#include "core/force_terms.h"
#include "core/modal/mode_selection.h"
#include "core/modal/modal_reduction.h"
#include "core/structure/assembly.h"
#include "core/structure/spring_terms.h"
#include "core/verify.h"
#include "studies/io/integrator_config.h"
#include "studies/io/json_reader.h"
#include "studies/io/model_file.h"
#include "studies/output/plot_script.h"
#include "studies/output/recorder.h"
#include "studies/run_loop.h"
#include "studies/structure_reduction.h"

namespace rq {
namespace {

namespace st = structure;

struct Channel {
  std::string label;  // "node 12 uy"
  int node = 0, dof = 0;
};

struct StructureStudy {
  std::string model_file;
  st::Model model;  // read by Parse
  StructureReduction reduction;
  StructureDamping damping;
  int direction = 0;  // 0 x, 1 y, 2 z
  excitation::SineWave sine;
  IntegratorConfig integrator;
  double t_end_s = 0.0, every_s = 0.0;
  std::vector<Channel> channels;  // the record list, groups expanded to their nodes
};

int DofByName(JsonObject& o) { return st::DofIndex(o.Choice("dof", st::DofNameList())); }

StructureStudy ParseStructure(const nlohmann::json& root, const std::string& source) {
  JsonObject top(root, source, "");
  StructureStudy s;
  top.Choice("study", {"structure"});
  s.model_file = PathRelativeTo(source, top.String("model"));
  // "reduction" required ("none" allowed), damping keys required, no damping when absent
  StructureReductionRules rules;
  rules.reduction_required = true;
  rules.none_allowed = true;
  s.reduction = ParseStructureReduction(top, rules);
  s.damping = ParseStructureDamping(top, rules, s.reduction);
  {
    JsonObject g = top.Object("ground_motion");
    const std::string dir = g.Choice("direction", {"x", "y", "z"});
    s.direction = dir[0] - 'x';
    JsonObject sine = g.Object("sine");
    s.sine.amplitude_m_s2 = sine.Number("amplitude_m_s2");
    s.sine.frequency_hz = sine.PositiveNumber("frequency_hz");
    const long long waves = sine.RequiredInteger("waves");
    if (waves < 1) sine.Fail("waves", "a whole number of waves >= 1");
    s.sine.waves = static_cast<int>(waves);
    s.sine.start_s = sine.NonNegativeNumber("start_s", 0.0);
    sine.Finish();
    g.Finish();
    s.sine.Validate();
  }
  {
    JsonObject integ = top.Object("integrator");
    s.integrator = ParseIntegratorConfig(integ);
  }
  if (s.integrator.method == "exact" && s.reduction.kind == StructureReduction::Kind::kNone)
    top.Fail("reduction", "a modal reduction (the exact integrator runs modal systems)");
  s.t_end_s = top.PositiveNumber("t_end_s");
  if (auto out = top.OptionalObject("output")) {
    s.every_s = out->PositiveNumber("every_s", 0.0);
    out->Finish();
  }
  // the model file is read here, so that a missing file, group or node is refused before
  // anything is built
  try {
    s.model = ReadModelFile(s.model_file);
  } catch (const InputError& e) {
    throw InputError(source + ": /model: " + e.what());
  }
  std::vector<Channel> group_channels;  // after the single nodes, in record order
  for (JsonObject& c : top.ObjectArray("record", true)) {
    const int dof = DofByName(c);
    if (c.Has("group")) {
      const std::string group = c.String("group");
      const st::NodeGroup* g = nullptr;
      try {
        g = &s.model.Group(group);
      } catch (const InputError& e) {
        throw InputError(source + ": " + c.PathOf("group") + ": " + e.what());
      }
      for (int node : g->nodes) {
        std::ostringstream label;
        label << group << " node " << node << " " << st::DofName(dof);
        group_channels.push_back({label.str(), node, dof});
      }
    } else {
      const long long node = c.RequiredInteger("node");
      bool known = false;
      for (const st::Node& n : s.model.nodes) known = known || n.id == node;
      if (!known) c.Fail("node", "a node of " + s.model_file);
      std::ostringstream label;
      label << "node " << node << " " << st::DofName(dof);
      s.channels.push_back({label.str(), static_cast<int>(node), dof});
    }
    c.Finish();
  }
  s.channels.insert(s.channels.end(), group_channels.begin(), group_channels.end());
  top.Finish();
  const double grid = s.integrator.fixed_grid() ? s.integrator.dt_s : 0.0;
  s.every_s = OutputInterval(s.t_end_s, s.every_s, grid, 2000, source);
  return s;
}

// the system a structure study integrates: the whole model, or its modes (q = phi eta),
// shaken at the supports, and the rows that give the recorded channels from its unknowns.
struct StructureSystem {
  std::unique_ptr<SecondOrderSystem> sys;
  Matrix rows;                       // (n_channels x n_sys): channel value = rows q_sys
  std::function<double(double)> ug;  // the ground acceleration, m/s^2
};

// the system of `study` on the assembled structure s (maps: the channels over its free
// DOFs); writes summary["reduction"]. quiet: no progress of the modes on stderr.
StructureSystem BuildStructureSystem(const StructureStudy& study, const st::AssembledStructure& s,
                                     const std::vector<Eigen::SparseVector<double>>& maps,
                                     const std::string& source, nlohmann::json& summary, bool quiet) {
  const st::Model& model = study.model;
  StructureSystem out;
  const excitation::SineWave sine = study.sine;
  const auto ug = [sine](double t) { return sine.Acceleration(t); };
  out.ug = ug;
  const Vector iota = s.TranslationInfluence().col(study.direction);
  const Vector m_iota = s.mass * iota;
  Matrix& rows = out.rows;
  std::unique_ptr<SecondOrderSystem>& sys = out.sys;
  if (study.reduction.kind == StructureReduction::Kind::kNone) {
    SparseMatrix c = s.damping;
    if (study.damping.kind == StructureDamping::Kind::kRayleigh) {
      const auto ab = StructureRayleigh(study.damping, 0.0, source, "/damping");
      c = c + ab.mass_per_s * s.mass + ab.stiffness_s * s.stiffness;
    }
    sys = std::make_unique<SecondOrderSystem>(s.mass, c, s.stiffness);
    sys->AddForceTerm(std::make_shared<SupportExcitation>(-m_iota, ug));
    for (auto& t : st::BuildSpringTerms(model, s)) sys->AddForceTerm(t);
    rows = Matrix::Zero(static_cast<int>(maps.size()), s.size());
    for (std::size_t k = 0; k < maps.size(); ++k) rows.row(k) = Vector(maps[k]).transpose();
    summary["reduction"] = "none";
  } else {
    const modal::Modes modes = SolveStructureModes(study.reduction, s, source, "/reduction", quiet);
    const modal::Participation part =
        modal::ComputeParticipation(modes, s.mass, s.TranslationInfluence());
    sys = std::make_unique<SecondOrderSystem>(
        ReduceStructure(modes, study.damping, s.damping, source, "/damping"));
    sys->AddForceTerm(std::make_shared<SupportExcitation>(-(modes.shapes.transpose() * m_iota), ug));
    for (auto& t : st::BuildModalSpringTerms(model, s, modes.shapes)) sys->AddForceTerm(t);
    rows = Matrix::Zero(static_cast<int>(maps.size()), modes.size());
    for (std::size_t k = 0; k < maps.size(); ++k)
      rows.row(k) = (Vector(maps[k]).transpose() * modes.shapes);
    const Vector f_hz = modes.frequency_hz();
    summary["reduction"] = {{"modes", modes.size()},
                            {"frequencies_hz", std::vector<double>(f_hz.data(), f_hz.data() + f_hz.size())},
                            {"effective_mass_fraction",
                             {part.fraction[0], part.fraction[1], part.fraction[2]}}};
  }
  return out;
}

// history.csv's columns: t, the ground acceleration, then d, v, a_abs of every channel.
void AddStructureColumns(HistoryChannels& h, const std::vector<Channel>& channels) {
  h.AddColumn("t_s");
  h.AddColumn("ug_acc_m_s2");
  for (const Channel& c : channels) {
    std::string base = c.label;
    for (char& ch : base)
      if (ch == ' ') ch = '_';
    for (const char* suffix : {"_d", "_v", "_a_abs"}) h.AddColumn(base + suffix);
  }
}

// summary.json's "channels" (each channel's peaks) and the peaks over every channel.
void AddChannelPeaks(const StructureStudy& study, const Peak& peak_ug,
                     const std::vector<Peak*>& peak_d, const std::vector<Peak*>& peak_a,
                     const Peak& peak_d_all, const Peak& peak_a_all, nlohmann::json& summary) {
  const int nc = static_cast<int>(study.channels.size());
  nlohmann::json ch = nlohmann::json::array();
  for (int k = 0; k < nc; ++k) {
    nlohmann::json c = {{"channel", study.channels[k].label},
                        {"peak_abs_displacement_m", peak_d[k]->value()},
                        {"peak_abs_absolute_acceleration_m_s2", peak_a[k]->value()}};
    if (peak_ug.value() > 0 && study.channels[k].dof == study.direction)
      c["acceleration_ratio_to_ground"] = peak_a[k]->value() / peak_ug.value();
    ch.push_back(c);
  }
  summary["channels"] = ch;
  const auto over_channels = [&](const Peak& p) {
    return nlohmann::json{
        {"value", p.value()},
        {"channel", p.where() >= 0 ? study.channels[p.where()].label : std::string("none")},
        {"t_s", p.t_s()}};
  };
  summary["peak_abs_displacement_m"] = over_channels(peak_d_all);
  summary["peak_abs_absolute_acceleration_m_s2"] = over_channels(peak_a_all);
}

nlohmann::json RunStructure(const StructureStudy& study, const std::string& source, OutputStage& stage,
                   bool quiet) {
  const st::Model& model = study.model;
  const st::AssembledStructure s = [&] {
    try {
      return st::Assemble(model);
    } catch (const InputError& e) {  // the assembly's checks know neither file nor path
      throw InputError(source + ": /model: " + study.model_file + ": " + e.what());
    }
  }();
  // channel maps over the free DOFs
  std::vector<Eigen::SparseVector<double>> maps;
  for (const Channel& c : study.channels) maps.push_back(s.DisplacementMap(c.node, c.dof));

  nlohmann::json summary;
  summary["study"] = "structure";
  summary["model"] = study.model_file;
  summary["free_dofs"] = s.size();
  summary["integrator"] = study.integrator.Label();
  summary["nonlinear_springs"] = model.nonlinear_springs.size();
  const StructureSystem system = BuildStructureSystem(study, s, maps, source, summary, quiet);
  const std::unique_ptr<SecondOrderSystem>& sys = system.sys;
  const Matrix& rows = system.rows;
  const auto& ug = system.ug;

  // --- run ---------------------------------------------------------------------------
  const bool fixed = study.integrator.fixed_grid();
  const double grid = fixed ? study.integrator.dt_s : study.every_s;
  const int64_t n_end = WholeSteps(study.t_end_s, grid, "t_end_s");
  const int64_t stride = fixed ? WholeSteps(study.every_s, grid, "output.every_s") : 1;
  State state = MakeState(sys->size(), 0.0, grid);
  auto integrator = MakeIntegrator(study.integrator);

  Recorder rec(stage);
  HistoryChannels& h = rec.history();
  AddStructureColumns(h, study.channels);
  rec.OpenHistory(n_end / stride + 1, source);
  const int nc = static_cast<int>(study.channels.size());
  Peak& peak_ug = rec.AddPeak();
  std::vector<Peak*> peak_d, peak_a;
  for (int k = 0; k < nc; ++k) {
    peak_d.push_back(&rec.AddPeak());
    peak_a.push_back(&rec.AddPeak());
  }
  // over every channel, with the channel where it is
  Peak& peak_d_all = rec.AddPeak();
  Peak& peak_a_all = rec.AddPeak();
  const auto on_sample = [&](const State& x) {
    const double t = x.time(), g = ug(t);
    peak_ug.Observe(t, g);
    h.Value(t);
    h.Value(g);
    const Vector d = rows * x.q, v = rows * x.v, a = rows * x.a;
    for (int k = 0; k < nc; ++k) {
      const double a_abs = a[k] + (study.channels[k].dof == study.direction ? g : 0.0);
      peak_d[k]->Observe(t, d[k]);
      peak_a[k]->Observe(t, a_abs);
      peak_d_all.Observe(t, d[k], k);
      peak_a_all.Observe(t, a_abs, k);
      h.Value(d[k]);
      h.Value(v[k]);
      h.Value(a_abs);
    }
    h.EndRow();
  };
  const StudyRun run = RunStudy(*integrator, *sys, state, n_end, stride, on_sample,
                                "structure " + study.integrator.Label(), quiet);
  h.Close();
  RecordStudyRun(run, state, *integrator, summary);
  summary["samples"] = h.rows();
  summary["ground_motion"] = {{"direction", std::string(1, static_cast<char>('x' + study.direction))},
                              {"peak_m_s2", peak_ug.value()}};
  AddChannelPeaks(study, peak_ug, peak_d, peak_a, peak_d_all, peak_a_all, summary);
  rec.WriteSummary(summary);
  std::string why;
  if (RunPlotScript("plot_structure_history.py", stage.stage(), &why) != 0 && !quiet)
    std::fprintf(stderr, "railquake: no history.png: %s\n", why.c_str());
  if (!run.failure.empty()) throw StepFailure(run.failure, run.failure_t_s, state.n);
  return summary;
}

class ParsedStructure : public ParsedStudy {
 public:
  ParsedStructure(StructureStudy study, std::string source)
      : study_(std::move(study)), source_(std::move(source)) {}
  nlohmann::json Run(OutputStage& stage, bool quiet) override {
    return RunStructure(study_, source_, stage, quiet);
  }

 private:
  StructureStudy study_;
  std::string source_;
};

class StructureKind : public StudyKind {
 public:
  std::string Name() const override { return "structure"; }
  std::string Description() const override {
    return "a structure model alone under a sine ground motion at its supports, modal or whole";
  }
  std::unique_ptr<ParsedStudy> Parse(const nlohmann::json& root,
                                     const std::string& source) const override {
    return std::make_unique<ParsedStructure>(ParseStructure(root, source), source);
  }
  std::vector<MetricInfo> Metrics() const override {
    return {{"peak_abs_displacement_m", "/peak_abs_displacement_m/value",
             "largest |relative displacement| of any recorded channel, m"},
            {"peak_abs_absolute_acceleration_m_s2", "/peak_abs_absolute_acceleration_m_s2/value",
             "largest |absolute acceleration| of any recorded channel, m/s^2"},
            {"peak_ground_acceleration_m_s2", "/ground_motion/peak_m_s2",
             "largest |ground acceleration| over the samples, m/s^2"},
            {"steps", "/steps", "integrator steps taken"},
            {"wall_s", "/wall_s", "wall time of the run, s"},
            {"status", "/status", "\"ok\" or \"failed\" (a step failed)"}};
  }
};

}  // namespace

const StudyKind& StructureStudyKind() {
  static const StructureKind kind;
  return kind;
}

nlohmann::json RunStructureStudy(const nlohmann::json& root, const std::string& source,
                                 OutputStage& stage, bool quiet) {
  return StructureStudyKind().Parse(root, source)->Run(stage, quiet);
}

}  // namespace rq
