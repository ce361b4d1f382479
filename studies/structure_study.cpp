#include "studies/structure_study.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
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
#include "studies/integrator_config.h"
#include "studies/json_reader.h"
#include "studies/model_file.h"
#include "studies/plot_script.h"
#include "studies/run_loop.h"

namespace rq {
namespace {

namespace st = structure;

struct Channel {
  std::string label;  // "node 12 uy"
  int node = 0, dof = 0;
};

struct StructureStudy {
  std::string model_file;
  enum class Reduction { kModes, kFmax, kNone } reduction = Reduction::kModes;
  int n_modes = 0;
  double fmax_hz = 0.0;
  enum class Damping { kNone, kRayleigh, kModal } damping = Damping::kNone;
  double zeta = 0.0, f1_hz = 0.0, f2_hz = 0.0;
  int direction = 0;  // 0 x, 1 y, 2 z
  excitation::SineWave sine;
  IntegratorConfig integrator;
  double t_end_s = 0.0, every_s = 0.0;
  std::vector<std::pair<std::string, int>> groups;  // (group, dof) to expand
  std::vector<Channel> channels;
};

int DofByName(JsonObject& o) {
  const std::string d = o.Choice("dof", {"ux", "uy", "uz", "rx", "ry", "rz"});
  static const char* kNames[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i)
    if (d == kNames[i]) return i;
  return 0;
}

StructureStudy Parse(const nlohmann::json& root, const std::string& source) {
  JsonObject top(root, source, "");
  StructureStudy s;
  top.Choice("study", {"structure"});
  s.model_file = PathRelativeTo(source, top.String("model"));
  if (top.Has("reduction") && root["reduction"].is_string()) {
    top.Choice("reduction", {"none"});
    s.reduction = StructureStudy::Reduction::kNone;
  } else {
    JsonObject r = top.Object("reduction");
    if (r.Has("modes")) {
      const long long n = r.RequiredInteger("modes");
      if (n < 1) r.Fail("modes", "a number of modes >= 1");
      s.n_modes = static_cast<int>(n);
    } else if (r.Has("fmax_hz")) {
      s.reduction = StructureStudy::Reduction::kFmax;
      s.fmax_hz = r.PositiveNumber("fmax_hz");
    } else {
      r.Fail("modes", "\"modes\": N or \"fmax_hz\": F (or \"reduction\": \"none\")");
    }
    r.Finish();
  }
  if (auto d = top.OptionalObject("damping")) {
    if (auto ray = d->OptionalObject("rayleigh")) {
      s.damping = StructureStudy::Damping::kRayleigh;
      s.zeta = ray->PositiveNumber("zeta");
      s.f1_hz = ray->PositiveNumber("f1_hz");
      s.f2_hz = ray->PositiveNumber("f2_hz");
      if (!(s.f2_hz > s.f1_hz)) ray->Fail("f2_hz", "a frequency above f1_hz");
      ray->Finish();
    } else if (auto mod = d->OptionalObject("modal")) {
      s.damping = StructureStudy::Damping::kModal;
      s.zeta = mod->PositiveNumber("zeta");
      mod->Finish();
      if (s.reduction == StructureStudy::Reduction::kNone)
        d->Fail("modal", "\"rayleigh\" damping (modal damping needs a modal reduction)");
    } else {
      d->Fail("rayleigh", "\"rayleigh\": {zeta, f1_hz, f2_hz} or \"modal\": {zeta}");
    }
    d->Finish();
  }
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
  if (s.integrator.method == "exact" && s.reduction == StructureStudy::Reduction::kNone)
    top.Fail("reduction", "a modal reduction (the exact integrator runs modal systems)");
  s.t_end_s = top.PositiveNumber("t_end_s");
  if (auto out = top.OptionalObject("output")) {
    s.every_s = out->PositiveNumber("every_s", 0.0);
    out->Finish();
  }
  for (auto& c : top.ObjectArray("record", true)) {
    const int dof = DofByName(c);
    if (c.Has("group")) {
      s.groups.emplace_back(c.String("group"), dof);
    } else {
      const long long node = c.RequiredInteger("node");
      std::ostringstream label;
      label << "node " << node << " " << st::DofName(dof);
      s.channels.push_back({label.str(), static_cast<int>(node), dof});
    }
    c.Finish();
  }
  top.Finish();
  const double grid = s.integrator.fixed_grid() ? s.integrator.dt_s : 0.0;
  s.every_s = OutputInterval(s.t_end_s, s.every_s, grid, 2000, source);
  return s;
}

}  // namespace

nlohmann::json RunStructureStudy(const nlohmann::json& root, const std::string& source,
                                 OutputStage& stage, bool quiet) {
  StructureStudy study = Parse(root, source);
  const st::Model model = ReadModelFile(study.model_file);
  const st::AssembledStructure s = st::Assemble(model);
  for (const auto& [group, dof] : study.groups)
    for (int node : model.Group(group).nodes) {
      std::ostringstream label;
      label << group << " node " << node << " " << st::DofName(dof);
      study.channels.push_back({label.str(), node, dof});
    }
  // channel maps over the free DOFs (throws InputError for an unknown node)
  std::vector<Eigen::SparseVector<double>> maps;
  for (const Channel& c : study.channels) maps.push_back(s.DisplacementMap(c.node, c.dof));

  // --- the system ------------------------------------------------------------------
  const excitation::SineWave sine = study.sine;
  const auto ug = [sine](double t) { return sine.Acceleration(t); };
  const Vector iota = s.TranslationInfluence().col(study.direction);
  const Vector m_iota = s.mass * iota;
  nlohmann::json summary;
  summary["study"] = "structure";
  summary["model"] = study.model_file;
  summary["free_dofs"] = s.size();
  summary["integrator"] = study.integrator.Label();
  summary["nonlinear_springs"] = model.nonlinear_springs.size();

  Matrix rows;  // (n_channels x n_sys): channel value = rows q_sys
  std::unique_ptr<SecondOrderSystem> sys;
  const auto rayleigh = [&]() {
    return modal::RayleighFromTwoFrequencies(2 * std::numbers::pi * study.f1_hz, 2 * std::numbers::pi * study.f2_hz,
                                             study.zeta);
  };
  if (study.reduction == StructureStudy::Reduction::kNone) {
    SparseMatrix c = s.damping;
    if (study.damping == StructureStudy::Damping::kRayleigh) {
      const auto ab = rayleigh();
      c = c + ab.mass_per_s * s.mass + ab.stiffness_s * s.stiffness;
    }
    sys = std::make_unique<SecondOrderSystem>(s.mass, c, s.stiffness);
    sys->AddForceTerm(std::make_shared<SupportExcitation>(-m_iota, ug));
    for (auto& t : st::BuildSpringTerms(model, s)) sys->AddForceTerm(t);
    rows = Matrix::Zero(static_cast<int>(maps.size()), s.size());
    for (std::size_t k = 0; k < maps.size(); ++k) rows.row(k) = Vector(maps[k]).transpose();
    summary["reduction"] = "none";
  } else {
    modal::ModalOptions o;
    o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
    modal::Modes modes;
    if (study.reduction == StructureStudy::Reduction::kModes) {
      o.n_modes = study.n_modes;
      if (study.n_modes > s.size()) {
        std::ostringstream os;
        os << source << ": /reduction/modes: expected at most " << s.size()
           << " (the free DOFs), got " << study.n_modes;
        throw InputError(os.str());
      }
      modes = modal::SolveModes(s.stiffness, s.mass, o);
    } else {
      o.n_modes = std::min(20, s.size());
      modes = modal::SolveModesBelow(s.stiffness, s.mass, study.fmax_hz, o);
    }
    const modal::Participation part =
        modal::ComputeParticipation(modes, s.mass, s.TranslationInfluence());
    if (study.damping == StructureStudy::Damping::kModal) {
      sys = std::make_unique<SecondOrderSystem>(modal::ReduceWithModalDamping(
          modes, Vector::Constant(modes.size(), study.zeta), s.damping));
    } else {
      modal::RayleighCoefficients ab;
      if (study.damping == StructureStudy::Damping::kRayleigh) ab = rayleigh();
      sys = std::make_unique<SecondOrderSystem>(
          modal::ReduceWithRayleigh(modes, ab, s.damping));
    }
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

  // --- run ---------------------------------------------------------------------------
  const bool fixed = study.integrator.fixed_grid();
  const double grid = fixed ? study.integrator.dt_s : study.every_s;
  const int64_t n_end = WholeSteps(study.t_end_s, grid, "t_end_s");
  const int64_t stride = fixed ? WholeSteps(study.every_s, grid, "output.every_s") : 1;
  State state = MakeState(sys->size(), 0.0, grid);
  auto integrator = MakeIntegrator(study.integrator);

  FILE* csv = std::fopen(stage.File("history.csv").c_str(), "w");
  if (!csv) throw std::runtime_error("cannot write " + stage.File("history.csv").string());
  std::fprintf(csv, "t_s,ug_acc_m_s2");
  for (const Channel& c : study.channels) {
    std::string base = c.label;
    for (char& ch : base)
      if (ch == ' ') ch = '_';
    std::fprintf(csv, ",%s_d,%s_v,%s_a_abs", base.c_str(), base.c_str(), base.c_str());
  }
  std::fprintf(csv, "\n");
  const int nc = static_cast<int>(study.channels.size());
  Vector peak_d = Vector::Zero(nc), peak_a = Vector::Zero(nc);
  double peak_ug = 0.0;
  int64_t samples = 0;
  const auto on_sample = [&](const State& x) {
    const double t = x.time(), g = ug(t);
    peak_ug = std::max(peak_ug, std::abs(g));
    std::fprintf(csv, "%.9g,%.9g", t, g);
    const Vector d = rows * x.q, v = rows * x.v, a = rows * x.a;
    for (int k = 0; k < nc; ++k) {
      const double a_abs = a[k] + (study.channels[k].dof == study.direction ? g : 0.0);
      peak_d[k] = std::max(peak_d[k], std::abs(d[k]));
      peak_a[k] = std::max(peak_a[k], std::abs(a_abs));
      std::fprintf(csv, ",%.9g,%.9g,%.9g", d[k], v[k], a_abs);
    }
    std::fprintf(csv, "\n");
    ++samples;
  };
  const StudyRun run = RunStudy(*integrator, *sys, state, n_end, stride, on_sample,
                                "structure " + study.integrator.Label(), quiet);
  std::fclose(csv);
  RecordStudyRun(run, state, *integrator, summary);
  summary["samples"] = samples;
  summary["ground_motion"] = {{"direction", std::string(1, static_cast<char>('x' + study.direction))},
                              {"peak_m_s2", peak_ug}};
  nlohmann::json ch = nlohmann::json::array();
  for (int k = 0; k < nc; ++k) {
    nlohmann::json c = {{"channel", study.channels[k].label},
                        {"peak_abs_displacement_m", peak_d[k]},
                        {"peak_abs_absolute_acceleration_m_s2", peak_a[k]}};
    if (peak_ug > 0 && study.channels[k].dof == study.direction)
      c["acceleration_ratio_to_ground"] = peak_a[k] / peak_ug;
    ch.push_back(c);
  }
  summary["channels"] = ch;
  std::string why;
  WriteTextFile(stage.File("summary.json"), summary.dump(2) + "\n");
  if (RunPlotScript("plot_structure_history.py", stage.stage(), &why) != 0 && !quiet)
    std::fprintf(stderr, "railquake: no history.png: %s\n", why.c_str());
  if (!run.failure.empty()) throw StepFailure(run.failure, run.failure_t_s, state.n);
  return summary;
}

}  // namespace rq
