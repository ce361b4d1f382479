#include "railquake_config.h"
#include "verification/scenario_report.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "core/verify.h"
#include "solvers/exact_modal.h"
#include "solvers/newmark.h"
#include "solvers/state_jumps.h"
#include "studies/batch/case_executor.h"
#include "studies/batch/overrides.h"
#include "studies/io/json_reader.h"
#include "studies/output/output_dir.h"
#include "studies/output/stop_signal.h"
#include "studies/scenario_study.h"
#include "studies/train_study.h"
#include "verification/baseline.h"
#include "verification/check.h"
#include "verification/structure_report.h"

namespace rq {
namespace fs = std::filesystem;
namespace {

const char* kScenarioStudy = RAILQUAKE_SOURCE_DIR "/data/studies/paper_scenario.json";
// the scenario file of this report (the seed's, or --study FILE): paths in it are relative
// to it
std::string& StudyFile() {
  static std::string file = kScenarioStudy;
  return file;
}
const char* kTrainStudy = RAILQUAKE_SOURCE_DIR "/data/studies/train_sine.json";
const char* kCar = RAILQUAKE_SOURCE_DIR "/data/trains/shinkansen_car.json";
const char* kSoftCar = RAILQUAKE_SOURCE_DIR "/data/trains/shinkansen_car_soft_roll.json";
constexpr double kTonf_N = 9806.65;  // 1 tonf

std::string F(double v, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

double Value(const nlohmann::json& s, const char* key) {
  if (!s.contains(key)) return std::nan("");
  const nlohmann::json& v = s[key];
  return v.is_object() ? v["value"].get<double>() : v.get<double>();
}

struct Run {
  std::string name, what;
  nlohmann::json summary;
};

// runs `root` (a variant of the scenario file, or of the train study when `train`) into
// dir; a StepFailure leaves its summary ("status": "failed"), an InputError is recorded
// as "error" with its message.
Run RunVariant(const std::string& name, const std::string& what, const nlohmann::json& root,
               const fs::path& dir, bool quiet, bool train = false) {
  if (!quiet) std::cerr << "railquake: verify scenario: " << name << " (" << what << ") ...\n";
  try {
    OutputStage stage(dir);
    WriteTextFile(stage.File("study.json"), root.dump(2) + "\n");
    try {
      if (train)
        RunTrainStudy(root, kTrainStudy, stage, true);
      else
        RunScenarioStudy(root, StudyFile(), stage, quiet);
    } catch (const StepFailure&) {
    }
    stage.Commit();
  } catch (const InputError& e) {
    return {name, what, {{"status", "error"}, {"message", e.what()}}};
  }
  return {name, what, ReadJsonFile((dir / "summary.json").string())};
}

// the report's independent runs as the cases of one batch (studies/batch): as many at once
// as the machine has cores, each a child `railquake run` of the scenario (or train) file
// with the variant's differences from that file as --set overrides, then moved to its
// folder. a variant that overrides cannot express (a key removed) runs in this process.
class VariantBatch {
 public:
  VariantBatch(const fs::path& out, bool quiet) : cases_(out / ".cases"), quiet_(quiet) {}

  void Add(const std::string& name, const std::string& what, const nlohmann::json& root,
           const fs::path& dir, bool train = false) {
    Pending p{name, what, root, dir, train, {}, false};
    const std::string file = train ? std::string(kTrainStudy) : StudyFile();
    nlohmann::json& base = train ? train_base_ : scenario_base_;
    if (base.is_null()) base = ReadJsonFile(file);
    // a key the variant removes (an integrator object replaced by another) is set as the
    // whole object that held it, after the other differences
    std::vector<std::string> parents;
    for (const nlohmann::json& op : nlohmann::json::diff(base, root)) {
      const std::string kind = op["op"].get<std::string>();
      const std::string path = op["path"].get<std::string>();
      if (kind == "remove")
        parents.push_back(nlohmann::json::json_pointer(path).parent_pointer().to_string());
      else if (kind == "replace" || kind == "add")
        p.spec.overrides.push_back({path, op["value"]});
      else
        p.in_process = true;
    }
    for (const std::string& parent : parents) {
      if (parent.empty()) p.in_process = true;  // the whole file: not an override
      if (p.in_process) break;
      p.spec.overrides.push_back({parent, root.at(nlohmann::json::json_pointer(parent))});
    }
    if (!p.in_process) {
      nlohmann::json check = base;
      try {
        batch::ApplyOverrides(check, p.spec.overrides, file);
      } catch (const InputError&) {
        check = nullptr;
      }
      p.in_process = check != root;  // what the child would run is not the variant
    }
    p.spec.name = name;
    p.spec.base_study = file;
    pending_.push_back(std::move(p));
  }

  // runs every variant added since the last call; their results are then Get's.
  void RunAll() {
    std::vector<batch::CaseSpec> specs;
    for (const Pending& p : pending_)
      if (!p.in_process) specs.push_back(p.spec);
    std::vector<batch::CaseOutcome> outcomes;
    if (!specs.empty()) {
      std::error_code ec;
      fs::remove_all(cases_, ec);  // never a case of an earlier build or report
      batch::ExecutorOptions o;
      o.quiet = quiet_;
      outcomes = batch::MakeLocalExecutor(o)->Run(specs, cases_, "verify scenario");
    }
    size_t k = 0;
    for (const Pending& p : pending_) {
      if (p.in_process) {
        done_[p.name] = RunVariant(p.name, p.what, p.root, p.dir, quiet_, p.train);
        continue;
      }
      const batch::CaseOutcome& o = outcomes.at(k++);
      std::error_code ec;
      fs::remove_all(p.dir, ec);
      fs::create_directories(p.dir.parent_path());
      if (fs::exists(cases_ / o.name)) fs::rename(cases_ / o.name, p.dir);
      if (o.status == "error")
        done_[p.name] = {p.name, p.what, {{"status", "error"}, {"message", o.message}}};
      else
        done_[p.name] = {p.name, p.what, o.summary};
    }
    pending_.clear();
    std::error_code ec;
    fs::remove_all(cases_, ec);
  }

  Run Get(const std::string& name) const { return done_.at(name); }

 private:
  struct Pending {
    std::string name, what;
    nlohmann::json root;
    fs::path dir;
    bool train = false;
    batch::CaseSpec spec;
    bool in_process = false;
  };
  fs::path cases_;
  bool quiet_ = false;
  nlohmann::json scenario_base_, train_base_;
  std::vector<Pending> pending_;
  std::map<std::string, Run> done_;
};

// the events of a summary named `what` (in time order).
std::vector<nlohmann::json> Events(const nlohmann::json& s, const std::string& what) {
  std::vector<nlohmann::json> out;
  if (s.contains("events"))
    for (const auto& e : s["events"])
      if (e["what"].get<std::string>() == what) out.push_back(e);
  return out;
}

// the first derailment of a run: time, wheel, side ("field" / "gauge"); t < 0: none.
struct FirstDerailment {
  double t_s = -1.0;
  std::string wheel, side;
};
FirstDerailment FirstDerail(const nlohmann::json& s) {
  FirstDerailment d;
  for (const char* side : {"field", "gauge"})
    for (const auto& e : Events(s, std::string("derailment_") + side + "_side"))
      if (d.t_s < 0 || e["t_s"].get<double>() < d.t_s) {
        d.t_s = e["t_s"].get<double>();
        d.wheel = e["wheel"].get<std::string>();
        d.side = side;
      }
  return d;
}

// the entry window: the car enters the viaduct at 0.4 s, in the first wave; 1.2 s.
nlohmann::json Window(const nlohmann::json& base, double t_end) {
  nlohmann::json w = base;
  w["structure"]["blocks"] = 1;  // one block, entered from the approach
  w["start"]["front_x_m"] = -20.0;
  w["t_end_s"] = t_end;
  w["output"]["vtk_every_s"] = 0.0;
  return w;
}

struct RoundOffRow {
  std::string method;
  double dt = 0.0, pier_error = 0.0, wheel_error = 0.0, wall_s = 0.0;
};

// one window of the time-step study: from the main run's state shortly before the first
// derailment, the same model at a smaller dt, read at every step.
struct DtRow {
  double dt = 0.0;
  std::string status = "ok";  // or the StepFailure's message
  double t_derail = -1.0;     // first wheel state change off the rail
  std::string wheel, side;
  double t_guard = -1.0;      // first guard contact
  double peak_guard_N = 0.0, t_peak_guard = 0.0;
  double peak_guard_lateral_N = 0.0;
  double wall_s = 0.0;
  int64_t halvings = 0, steps = 0;
};

struct Results {
  bool quick = false;
  Run main, half, w_exact, w_newmark, w_ida;
  std::vector<Run> sensitivity;  // the main run with one assumed parameter changed
  std::vector<Run> amplitudes;   // the main run at 4 ... 10 m/s^2
  std::vector<Run> frequencies;  // the car on rigid track, 0.5 ... 3 Hz at 5.4 m/s^2
  std::vector<double> scan_hz;
  std::vector<DtRow> dt_rows;
  double dt_t0 = 0.0, dt_window = 0.0;
  bool derailed_main = false;
  double smallest_derailing_amplitude = 0.0;  // when the main run does not derail
  Run derailing;                              // that case, in full
  bool have_half = false, have_ida = false;
  std::vector<RoundOffRow> roundoff;
  double roundoff_t0 = 0.0, roundoff_window = 0.0;
  double ref_pier_change = 0.0, ref_wheel_change = 0.0;
};

// the studies that run beside the batch (RunScenarioReport) poll this between steps: set when
// the report itself stops (an exception in the main thread), like a signal.
std::atomic<bool> g_side_cancel{false};
void PollSide() {
  ThrowIfStopRequested();
  if (g_side_cancel.load(std::memory_order_relaxed)) throw Interrupted(0);
}

// from the entry window's state at t0 (the car on the viaduct, shaking), a window of
// length T by exact m1 and Newmark at 1e-5, 1e-6, 1e-7 s against exact m3 at 1e-6 s
// (order 6): the end-of-window pier-top displacement and the leading right wheel's d_y.
void RoundOff(const nlohmann::json& window_root, Results& r, bool quiet) {
  const ScenarioStudy study = ParseScenarioStudy(window_root, StudyFile());
  ScenarioModel sm = BuildScenario(study, true);
  const coupled::TrainOnStructure& c = sm.coupled;
  const SecondOrderSystem& sys = *c.system;
  const double t0 = 0.6, T = 1e-3;
  r.roundoff_t0 = t0;
  r.roundoff_window = T;
  State s = c.InitialState(0.0, 1e-4);
  {
    ExactModalOptions o;
    o.force_rtol = 1e-8;
    ExactModal ex(o);
    ex.Initialize(sys, s);
    ex.AdvanceTo(s, 6000);
  }
  const Vector pier_row =
      (Vector(sm.assembled->DisplacementMap(sm.middle_pier_top_nodes.at(0), 1)).transpose() * c.phi_s)
          .transpose();
  const auto measure = [&](const State& x, double& pier, double& dy) {
    pier = pier_row.dot(x.q.tail(c.n_s) + (x.q_lo.size() ? Vector(x.q_lo.tail(c.n_s)) : Vector::Zero(c.n_s)));
    State y = x;
    if (y.q_lo.size()) y.q += y.q_lo;
    std::vector<contact::WheelReading> rd;
    c.Read(y, rd);
    dy = rd[1].input.dy;  // car1.ws1.right
  };
  double pier0 = 0.0, dy0 = 0.0;
  measure(s, pier0, dy0);
  const auto run = [&](Integrator& integ, double dt, double& pier, double& dy) {
    State y = s;
    y.t0 = s.time();
    y.n = 0;
    y.h = dt;
    y.q_lo.resize(0);
    y.v_lo.resize(0);
    integ.Initialize(sys, y);
    integ.AdvanceTo(y, std::llround(T / dt));
    measure(y, pier, dy);
  };
  double ref_pier = 0.0, ref_dy = 0.0;
  {
    ExactModalOptions o;
    o.degree = 3;
    ExactModal ex(o);
    run(ex, 1e-6, ref_pier, ref_dy);
  }
  r.ref_pier_change = ref_pier - pier0;
  r.ref_wheel_change = ref_dy - dy0;
  for (const double dt : {1e-5, 1e-6, 1e-7}) {
    for (int method = 0; method < 2; ++method) {
      PollSide();
      if (!quiet)
        std::cerr << "railquake: verify scenario: round-off, " << (method == 0 ? "exact" : "newmark")
                  << " dt " << dt << " ...\n";
      const auto t_start = std::chrono::steady_clock::now();
      double pier = 0.0, dy = 0.0;
      if (method == 0) {
        ExactModal ex;
        run(ex, dt, pier, dy);
      } else {
        NewmarkOptions o = NewmarkOptions::AverageAcceleration();
        o.force_rtol = 1e-10;
        // the seed's Newmark (§6.1), whose round-off this window shows: the total form
        // (the default, the acceleration form, does not lose the bits)
        o.form = NewmarkForm::kTotal;
        Newmark nm(o);
        run(nm, dt, pier, dy);
      }
      RoundOffRow row;
      row.method = method == 0 ? "exact m1" : "Newmark (average acceleration, total form)";
      row.dt = dt;
      row.pier_error = std::abs(pier - ref_pier) / std::abs(r.ref_pier_change);
      row.wheel_error = std::abs(dy - ref_dy) / std::abs(r.ref_wheel_change);
      row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      r.roundoff.push_back(row);
    }
  }
}

// the start of the time-step study: t0 = 0.01 s below the first derailment less 0.05 s.
double DtStart(double t_derail) { return std::max(0.0, std::floor((t_derail - 0.05) * 100.0) / 100.0); }

// the windows of the time-step study from the state s (at t0), each of length T at each dt,
// the wheels read at every step: the first derailment (time, wheel, side), the first guard
// contact and the peak guard force.
void DtWindows(const ScenarioModel& sm, const ScenarioStudy& study, const State& s, double T,
               Results& r, bool quiet) {
  const coupled::TrainOnStructure& c = sm.coupled;
  const SecondOrderSystem& sys = *c.system;
  r.dt_t0 = s.time();
  r.dt_window = T;
  std::vector<contact::WheelReading> rd;
  // steps that divide the scenario's 1e-4 s, so that a block copy falls on a step
  for (const double dt : {1e-4, 2e-5, 1e-5, 2e-6, 1e-6}) {
    if (!quiet) std::cerr << "railquake: verify scenario: time-step study, dt " << dt << " ...\n";
    const auto t_start = std::chrono::steady_clock::now();
    DtRow row;
    row.dt = dt;
    State y = s;
    y.t0 = s.time();
    y.n = 0;
    y.h = dt;
    if (y.q_lo.size()) y.q += y.q_lo;
    if (y.v_lo.size()) y.v += y.v_lo;
    y.q_lo.resize(0);
    y.v_lo.resize(0);
    const double y_t0 = y.t0;
    JumpingIntegrator ex(
        std::make_unique<ExactModal>(study.integrator.exact),
        [&c, y_t0, dt](int64_t n) { return c.NextBlockCopy(n, y_t0, dt); },
        [&c](State& x) { c.CopyFreeBlock(x); });
    ex.Initialize(sys, y);
    const int64_t n_end = std::llround(T / dt);
    try {
      for (int64_t n = 1; n <= n_end; ++n) {
        PollSide();
        ex.AdvanceTo(y, n);
        c.Read(y, rd);
        const double t = y.time();
        for (size_t w = 0; w < rd.size(); ++w) {
          const contact::WheelState st = rd[w].state;
          if (row.t_derail < 0 && (st == contact::WheelState::kDerailedField ||
                                   st == contact::WheelState::kDerailedGauge)) {
            row.t_derail = t;
            row.wheel = c.contact->WheelName(static_cast<int>(w));
            row.side = st == contact::WheelState::kDerailedField ? "field" : "gauge";
          }
          row.peak_guard_lateral_N = std::max(row.peak_guard_lateral_N, rd[w].output.guard_lateral_N);
          const double g = rd[w].output.guard_N;
          if (g > 0 && row.t_guard < 0) row.t_guard = t;
          if (g > row.peak_guard_N) {
            row.peak_guard_N = g;
            row.t_peak_guard = t;
          }
        }
      }
    } catch (const StepFailure& e) {
      row.status = e.what();
    }
    row.halvings = ex.stats().rejected;
    row.steps = ex.stats().steps;
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    r.dt_rows.push_back(row);
  }
}

// the time-step study of root from its state at t0 = DtStart(t_derail), shortly before its
// first derailment, as the scenario's own integrator and step give it. t_derail >= 0: that of
// the main run (its events); t_derail < 0: found here, so that the study can run beside the
// batch that makes the main run: the scenario integrated from 0, the wheels read after every
// step as the run loop reads them (so the first derailment is the main run's event), the state
// kept at every start the study could take. returns the derailment time (< 0: none by t_end,
// no windows).
double DtStudy(const nlohmann::json& root, double t_derail, double T, Results& r, bool quiet) {
  const ScenarioStudy study = ParseScenarioStudy(root, StudyFile());
  ScenarioModel sm = BuildScenario(study, true);
  const coupled::TrainOnStructure& c = sm.coupled;
  const double h0 = study.integrator.dt_s;
  State s = c.InitialState(0.0, h0);
  std::unique_ptr<Integrator> ex = MakeScenarioIntegrator(study.integrator, c);
  ex->Initialize(*c.system, s);
  if (t_derail >= 0) {
    ex->AdvanceTo(s, std::llround(DtStart(t_derail) / h0));
    DtWindows(sm, study, s, T, r, quiet);
    return t_derail;
  }
  std::map<int64_t, State> starts;  // at n = llround(t0 / h0), t0 = 0, 0.01, 0.02, ...
  int next = 0;
  const auto keep = [&](const State& x) {
    while (std::llround(next * 0.01 / h0) < x.n) ++next;
    if (std::llround(next * 0.01 / h0) == x.n) starts.emplace(x.n, x);
  };
  keep(s);
  std::vector<contact::WheelReading> rd;
  const int64_t n_end = std::llround(study.t_end_s / h0);
  double t_d = -1.0;
  for (int64_t n = 1; n <= n_end && t_d < 0; ++n) {
    PollSide();
    try {
      ex->AdvanceTo(s, n);
    } catch (const StepFailure&) {
      return -1.0;  // the main run fails here too, before any derailment: the caller decides
    }
    keep(s);
    c.Read(s, rd);
    for (const contact::WheelReading& w : rd)
      if (w.state == contact::WheelState::kDerailedField || w.state == contact::WheelState::kDerailedGauge)
        t_d = s.time();
    // a later derailment starts later: the starts before this step's are not needed any more
    starts.erase(starts.begin(), starts.lower_bound(std::llround(DtStart(s.time()) / h0)));
  }
  if (t_d < 0) return t_d;
  const auto at = starts.find(std::llround(DtStart(t_d) / h0));
  RQ_VERIFY(at != starts.end(), "time-step study: no state kept at t0 = " << DtStart(t_d));
  DtWindows(sm, study, at->second, T, r, quiet);
  return t_d;
}

verification::Check Agree(const std::string& name, const std::string& ref, double computed,
                          double expected, double limit, const std::string& unit = "") {
  verification::Check c;
  c.group = "scenario";
  c.name = name;
  c.reference = ref;
  c.computed = computed;
  c.expected = expected;
  c.limit = limit;
  c.unit = unit;
  return c;
}

// the number of checks MakeChecks makes: every one is made whatever happened in the runs
// (one whose event did not occur, or whose run is missing, is not exercised and fails).
// quick: the static sum and the entry window by exact against Newmark (3); full: also the
// window against IDA (3), the whole run at dt / 2 (2), the time-step study (2), the
// amplitude sweep (1) and the round-off window at 1e-6 and 1e-7 s (2).
constexpr int kQuickChecks = 1 + 3;
constexpr int kFullChecks = kQuickChecks + 3 + 2 + 2 + 1 + 2;

verification::Checks MakeChecks(const Results& r) {
  verification::Checks out;
  const double nan = std::nan("");
  const nlohmann::json& m = r.main.summary;
  const bool has_static = m.contains("static");
  out.push_back(Agree("static wheel loads of the car on the viaduct: their sum", "the car's weight",
                      has_static ? m["static"]["sum_N"].get<double>() : nan,
                      has_static ? m["static"]["train_weight_N"].get<double>() : nan, 1e-9, "N"));
  const nlohmann::json& e = r.w_exact.summary;
  const nlohmann::json& n = r.w_newmark.summary;
  const char* keys[] = {"max_wheel_lift_m", "max_relative_lateral_displacement_m", "pier_top_accel_ratio"};
  const double limits[] = {0.02, 0.02, 0.01};
  // a quantity the reference has as 0 (no wheel lift in the window, no shaking) did not
  // occur: comparing 0 with 0 is not a pass, so the check is then not exercised
  const auto agree = [&](const std::string& name, const std::string& ref, double x, double y, double lim) {
    verification::Check c = Agree(name, ref, x, y, lim);
    c.exercised = y != 0.0;
    return c;
  };
  for (int k = 0; k < 3; ++k)
    out.push_back(agree(std::string("entry window, exact m1: ") + keys[k], "Newmark, same model and dt",
                        Value(e, keys[k]), Value(n, keys[k]), limits[k]));
  if (r.quick) return out;
  // the full report: every check below is made, run or not
  for (int k = 0; k < 3; ++k) {
    verification::Check c = agree(std::string("entry window, exact m1: ") + keys[k], "IDA (rtol 1e-6)",
                                  Value(e, keys[k]), r.have_ida ? Value(r.w_ida.summary, keys[k]) : nan, 0.03);
    c.exercised = c.exercised && r.have_ida;
    out.push_back(c);
  }
  {
    const nlohmann::json none = nlohmann::json::object();
    const nlohmann::json& h = r.have_half ? r.half.summary : none;
    verification::Check l = Agree("max wheel lift at dt", "the same at dt / 2", Value(m, "max_wheel_lift_m"),
                                  Value(h, "max_wheel_lift_m"), 0.02, "m");
    l.exercised = Value(h, "max_wheel_lift_m") > 0.0;
    out.push_back(l);
    // a guard force that did not occur is not a pass: the check is then "not exercised"
    verification::Check g = Agree("max guard force at dt", "the same at dt / 2",
                                  Value(m, "max_guard_force_kN"), Value(h, "max_guard_force_kN"), 0.05, "kN");
    g.exercised = Value(h, "max_guard_force_kN") > 0.0;
    out.push_back(g);
  }
  // the time-step study: the two finest steps agree on the peak guard force within 5 %
  // and on the first derailment within 1 ms (ten steps of the scenario's 1e-4 s); it runs
  // only on a derailing run: without one, both checks are not exercised
  {
    const bool have = r.dt_rows.size() >= 2;
    const DtRow none;
    const DtRow& a = have ? r.dt_rows[r.dt_rows.size() - 2] : none;
    const DtRow& b = have ? r.dt_rows.back() : none;
    verification::Check g = Agree("time-step study: peak guard force at dt " + F(have ? a.dt : 2e-6),
                                  "the same at dt " + F(have ? b.dt : 1e-6), a.peak_guard_N / 1e3,
                                  b.peak_guard_N / 1e3, 0.05, "kN");
    g.exercised = have && b.peak_guard_N > 0.0 && a.status == "ok" && b.status == "ok";
    out.push_back(g);
    verification::Check d = Agree("time-step study: first derailment at dt " + F(have ? a.dt : 2e-6),
                                  "the same at dt " + F(have ? b.dt : 1e-6), a.t_derail, b.t_derail, 1e-3, "s");
    d.absolute = true;
    d.exercised = have && a.t_derail >= 0.0 && b.t_derail >= 0.0;
    out.push_back(d);
  }
  // every derailing run of the amplitude sweep ran to its end
  {
    int derailing = 0, completed = 0;
    for (const Run& x : r.amplitudes)
      if (x.summary.contains("derailed_wheels") && !x.summary["derailed_wheels"].empty()) {
        ++derailing;
        if (x.summary["status"] == "ok") ++completed;
      }
    verification::Check c =
        Agree("amplitude sweep 4-10 m/s^2: derailing runs that completed", "all of them",
              completed, derailing, 0.0);
    c.exercised = derailing > 0;
    out.push_back(c);
  }
  for (const double dt : {1e-6, 1e-7}) {
    double error = nan;
    for (const RoundOffRow& row : r.roundoff)
      if (row.method == "exact m1" && std::abs(row.dt / dt - 1.0) < 1e-9) error = row.pier_error;
    out.push_back(Agree("round-off window, exact m1 at dt " + F(dt) + ": pier-top displacement change",
                        "exact m3 at 1e-6 s", 1.0 + error, 1.0, 1e-4));
  }
  return out;
}

// the seed's sequence (§6.2, Fig. 11-13) beside a run's.
std::string SequenceRows(const nlohmann::json& s) {
  std::ostringstream md;
  const bool has_rise = s.contains("max_wheel_rise_m");
  const FirstDerailment d = FirstDerail(s);
  const auto first_after = [&](const char* what, double t) -> std::string {
    for (const auto& e : Events(s, what))
      if (e["t_s"].get<double>() >= t)
        return e["wheel"].get<std::string>() + " at " + F(e["t_s"].get<double>()) + " s";
    return "none";
  };
  const std::vector<nlohmann::json> impacts = Events(s, "guard_impact");
  const std::vector<nlohmann::json> returns = Events(s, "returned_to_rail");
  const double guard_kN = Value(s, "max_guard_force_kN");
  const double guard_y_kN = Value(s, "max_guard_lateral_force_kN");
  md << "| wheel rise (vertical displacement of the wheel relative to its rail, Fig. 11) | about 7 cm | "
     << (has_rise ? F(1e3 * Value(s, "max_wheel_rise_m")) + " mm (" +
                        s["max_wheel_rise_m"]["wheel"].get<std::string>() + ")"
                  : std::string("not reported"))
     << "; clearance lift " << F(1e3 * Value(s, "max_wheel_lift_m")) << " mm |\n"
     << "| largest relative lateral displacement d_y (Fig. 12) | beyond u_d1 = 70 mm | "
     << F(1e3 * Value(s, "max_relative_lateral_displacement_m")) << " mm ("
     << s["max_relative_lateral_displacement_m"]["wheel"].get<std::string>() << ") |\n"
     << "| first derailment | right wheel of the 1st wheelset, to the field side | "
     << (d.t_s < 0 ? std::string("none") : d.wheel + ", " + d.side + " side, at " + F(d.t_s) + " s")
     << "; derailed wheels: " << s["derailed_wheels"].size() << " |\n"
     << "| touch-down on the track | yes | " << (d.t_s < 0 ? std::string("-") : first_after("touchdown_track", d.t_s))
     << " |\n"
     << "| guard impacts, transverse force (Fig. 13) | yes, peak about 22.5 tonf (220.6 kN) | "
     << impacts.size() << " impacts; first "
     << (impacts.empty() ? std::string("none") : first_after("guard_impact", 0.0))
     << "; peak transverse force " << F(guard_y_kN) << " kN = " << F(guard_y_kN * 1e3 / kTonf_N)
     << " tonf; peak normal force " << F(guard_kN)
     << " kN (it includes a wheel carried on a guard's top) |\n"
     << "| back onto the rail | yes | " << returns.size() << " returns"
     << (returns.empty() ? std::string("") : "; first " + first_after("returned_to_rail", 0.0)) << " |\n"
     << "| wheel left the guards (deviated) | no | " << (s["deviated"].get<bool>() ? "yes" : "no") << " |\n"
     << "| run | completes | " << s["status"].get<std::string>() << ", " << F(s["simulated_s"].get<double>())
     << " s simulated in " << F(s["wall_s"].get<double>()) << " s wall"
     << (s.contains("coupling") ? ", " + std::to_string(s["coupling"].value("step_halvings", 0)) +
                                      " step halvings"
                                : std::string(""))
     << " |\n";
  return md.str();
}

std::string PaperTable(const Results& r) {
  const nlohmann::json& s = r.main.summary;
  std::ostringstream md;
  md << "The scenario `data/studies/paper_scenario.json` (" << s["steps"] << " steps of "
     << F(s["dt_s"].get<double>()) << " s, " << s["train_modes"] << " train modes + "
     << s["structure_modes"] << " structure modes, " << s["structure_free_dofs"]
     << " structure DOFs). ";
  if (s.contains("train_on_structure"))
    md << "The car is on the viaduct from "
       << F(s["train_on_structure"]["first_wheelset_enters_s"].get<double>()) << " s (leading wheelset) to "
       << F(s["train_on_structure"]["last_wheelset_leaves_s"].get<double>()) << " s (last wheelset).";
  md << "\n\n| quantity | seed (paper) | railquake |\n|---|---|---|\n"
     << "| peak transverse acceleration, top of the middle pier / input (Fig. 9-10) | about 1.3 | "
     << F(Value(s, "pier_top_accel_ratio")) << " (at " << F(s["pier_top_accel_ratio"]["t_s"].get<double>())
     << " s); " << F(s["pier_top_accel_ratio"]["after_first_second"]["value"].get<double>())
     << " after the first second of shaking |\n"
     << SequenceRows(s)
     << "| largest Q/P, largest unloading ratio | not given | " << F(Value(s, "max_Q_over_P")) << ", "
     << F(Value(s, "max_unloading_ratio")) << " |\n\n";
  if (r.quick) {
    // the window ends before the full run's derailment, and no sweep was run
    md << "**--quick: the main run is the " << F(s["simulated_s"].get<double>())
       << " s entry window, not the scenario file's whole run.** Whether and where the car derails "
          "is the full report's (`railquake verify scenario`).\n\n";
  } else if (!r.derailed_main && r.smallest_derailing_amplitude > 0.0) {
    md << "**The car does not derail at the seed's amplitude.** The smallest amplitude of the sweep "
          "below at which it does is "
       << F(r.smallest_derailing_amplitude) << " m/s^2; that case in full (runs/derailing/):\n\n"
       << "| quantity | seed (paper) | railquake at " << F(r.smallest_derailing_amplitude)
       << " m/s^2 |\n|---|---|---|\n"
       << SequenceRows(r.derailing.summary) << "\n";
  } else if (!r.derailed_main) {
    md << "**The car does not derail at the seed's amplitude, nor at any amplitude of the sweep.**\n\n";
  }
  md << "The first transverse mode of the viaduct is " << F(s["structure_frequencies_hz"][0].get<double>())
     << " Hz with 5 % Rayleigh damping (assumed); a 2.5 Hz oscillator driven at 1 Hz transmits "
        "1 / (1 - 0.4^2) = 1.19 in steady state, and the untapered sine's start transient rings that "
        "mode. Parameters the seed does not give, and their values here, are in "
        "data/studies/README.md, data/structures/README.md and data/trains/README.md.\n\n"
     << "![Fig. 9-13](main/scenario.png)\n\n"
     << "Separate figures: main/fig09_base_acceleration.png, main/fig10_pier_top_acceleration.png, "
        "main/fig11_wheel_vertical.png, main/fig12_relative_lateral.png, main/fig13_guard_force.png. "
        "The deformed viaduct and the car body over time: main/vtk/scenario.pvd (ParaView).\n";
  return md.str();
}

std::string DtTable(const Results& r) {
  if (r.dt_rows.empty()) return "Not run (--quick, or no derailment in the main run).\n";
  std::ostringstream md;
  md << "From the main run's state at t = " << F(r.dt_t0) << " s (shortly before its first "
     << "derailment), a window of " << F(r.dt_window) << " s of the same model at each dt, the "
     << "wheels read at every step (seed: impacts need dt 1e-6 ... 1e-8):\n\n"
     << "| dt (s) | steps | step halvings | first derailment | first guard contact (s) | peak guard "
        "force (kN) | at (s) | change of the peak against the next finer dt | peak transverse "
        "guard force (kN) | wall s | status |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < r.dt_rows.size(); ++k) {
    const DtRow& x = r.dt_rows[k];
    std::string change = "-";
    if (k + 1 < r.dt_rows.size() && r.dt_rows[k + 1].peak_guard_N > 0)
      change = F(100.0 * (x.peak_guard_N / r.dt_rows[k + 1].peak_guard_N - 1.0), 3) + " %";
    md << "| " << F(x.dt) << " | " << x.steps << " | " << x.halvings << " | "
       << (x.t_derail < 0 ? std::string("none") : x.wheel + " " + x.side + " side at " + F(x.t_derail, 6) + " s")
       << " | " << (x.t_guard < 0 ? std::string("none") : F(x.t_guard, 6)) << " | "
       << F(x.peak_guard_N / 1e3) << " | " << F(x.t_peak_guard, 6) << " | " << change << " | "
       << F(x.peak_guard_lateral_N / 1e3) << " | " << F(x.wall_s, 3) << " | " << (x.status == "ok" ? "ok" : "failed: " + x.status) << " |\n";
  }
  // the coarsest dt whose peak and first derailment are within 5 % (and 1 ms) of the finest
  const DtRow& fine = r.dt_rows.back();
  for (const DtRow& x : r.dt_rows) {
    if (x.status != "ok" || fine.status != "ok" || fine.peak_guard_N <= 0 || fine.t_derail < 0) break;
    if (std::abs(x.peak_guard_N / fine.peak_guard_N - 1.0) <= 0.05 && x.t_derail >= 0 &&
        std::abs(x.t_derail - fine.t_derail) <= 1e-3) {
      md << "\nThe coarsest dt within 5 % of the finest on the peak guard force and within 1 ms on "
            "the first derailment is **"
         << F(x.dt) << " s**.";
      if (x.dt >= 1e-4 * (1 - 1e-9))
        md << " This disagrees with the seed, which says impacts need 1e-6 ... 1e-8 s. The cause is "
              "the contact laws' stiffness, not the integrator: a guard of 2e9 N/m^2 per embedded "
              "area pushes a wheel with at most k_G h = 2e8 N/m (its full 0.1 m height in the "
              "overlap), so a wheelset (1780 kg) bounces off it with a period 2 pi sqrt(m / k) of "
              "19 ms or more, nearly two hundred steps of 1e-4 s. The seed does not give its contact stiffnesses; stiffer "
              "ones would need smaller steps (the exact scheme halves a step whose iteration does "
              "not converge, docs/exact_integration.md, and the column 'step halvings' counts them).";
      md << "\n";
      break;
    }
  }
  return md.str();
}

std::string SweepTable(const std::vector<Run>& runs, const std::string& first_col) {
  std::ostringstream md;
  md << "| " << first_col << " | status | max rise (mm) | max abs d_y (mm) | first derailment | guard "
        "impacts | peak guard force, transverse / normal (kN) | returns to the rail | deviated | "
        "wall s |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& x : runs) {
    const nlohmann::json& s = x.summary;
    if (s.value("status", "") == "error") {
      md << "| " << x.what << " | error: " << s["message"].get<std::string>() << " |||||||||\n";
      continue;
    }
    const FirstDerailment d = FirstDerail(s);
    const double rise = s.contains("max_wheel_rise_m") ? Value(s, "max_wheel_rise_m") : std::nan("");
    md << "| " << x.what << " | " << s["status"].get<std::string>() << " | " << F(1e3 * rise) << " | "
       << F(1e3 * Value(s, "max_relative_lateral_displacement_m")) << " | "
       << (d.t_s < 0 ? std::string("none") : d.wheel + " " + d.side + " at " + F(d.t_s) + " s") << " | "
       << Events(s, "guard_impact").size() << " | " << F(Value(s, "max_guard_lateral_force_kN")) << " / "
       << F(Value(s, "max_guard_force_kN")) << " | "
       << Events(s, "returned_to_rail").size() << " | " << (s["deviated"].get<bool>() ? "yes" : "no")
       << " | " << F(s["wall_s"].get<double>(), 3) << " |\n";
  }
  return md.str();
}

std::string AmplitudeTable(const Results& r) {
  if (r.amplitudes.empty()) return "Not run in --quick mode.\n";
  return "The scenario file with the sine's amplitude changed (every other parameter as given):\n\n" +
         SweepTable(r.amplitudes, "amplitude");
}

std::string FrequencyTable(const Results& r) {
  if (r.frequencies.empty()) return "Not run in --quick mode.\n";
  return "The car alone on rigid track (data/studies/train_sine.json: the same car, profiles, "
         "track surface; its guard at 0.16 m, 0.15 m tall), 5 waves of 5.4 m/s^2 at each frequency, "
         "t_end = start + 5 / f + 1.5 s. Where is the car most sensitive?\n\n" +
         SweepTable(r.frequencies, "frequency");
}

std::string IntegratorTable(const Results& r) {
  std::ostringstream md;
  md << "The entry window: the same file with the car's front at -20 m, so that it enters the "
        "viaduct at 0.4 s, during the first wave, for " << F(r.w_exact.summary["simulated_s"].get<double>())
     << " s. Same coupled model (train modes + structure modes, the same contact term) by each "
        "integrator.\n\n"
     << "| integrator | steps | wall s | max lift (mm) | max abs d_y (mm) | max Q/P | pier-top ratio | "
        "status |\n|---|---|---|---|---|---|---|---|\n";
  std::vector<const Run*> runs{&r.w_exact, &r.w_newmark};
  if (r.have_ida) runs.push_back(&r.w_ida);
  for (const Run* x : runs) {
    const nlohmann::json& s = x->summary;
    md << "| " << x->what << " | " << s["steps"] << " | " << F(s["wall_s"].get<double>()) << " | "
       << F(1e3 * Value(s, "max_wheel_lift_m")) << " | "
       << F(1e3 * Value(s, "max_relative_lateral_displacement_m")) << " | " << F(Value(s, "max_Q_over_P"))
       << " | " << F(Value(s, "pier_top_accel_ratio"), 6) << " | " << s["status"].get<std::string>() << " |\n";
  }
  const double we = r.w_exact.summary["wall_s"].get<double>();
  md << "\nWall-time ratios in this run: Newmark / exact "
     << F(r.w_newmark.summary["wall_s"].get<double>() / we, 3);
  if (r.have_ida) md << ", IDA / exact " << F(r.w_ida.summary["wall_s"].get<double>() / we, 3);
  md << ". The exact scheme iterated " << F(r.w_exact.summary["coupling"]["mean_iterations_per_step"].get<double>(), 3)
     << " times a step on average (at most " << r.w_exact.summary["coupling"]["max_iterations_in_step"]
     << "), final unbalanced force at most "
     << F(r.w_exact.summary["coupling"]["max_final_residual_N"].get<double>(), 3) << " N.\n";
  return md.str();
}

std::string ConvergenceTable(const Results& r) {
  if (!r.have_half) return "Not run in --quick mode.\n";
  std::ostringstream md;
  const nlohmann::json &a = r.main.summary, &b = r.half.summary;
  md << "| quantity | dt = " << F(a["dt_s"].get<double>()) << " s | dt = " << F(b["dt_s"].get<double>())
     << " s | change |\n|---|---|---|---|\n";
  for (const char* k : {"max_wheel_lift_m", "max_relative_lateral_displacement_m", "max_guard_force_kN",
                        "max_Q_over_P", "pier_top_accel_ratio"}) {
    const double x = Value(a, k), y = Value(b, k);
    md << "| " << k << " | " << F(x, 6) << " | " << F(y, 6) << " | "
       << (y != 0.0 ? F(100.0 * (x / y - 1.0), 3) + " %" : std::string("-")) << " |\n";
  }
  md << "\nThe scenario's dt (" << F(a["dt_s"].get<double>()) << " s) is the converged one used for the "
     << "speed figures.\n";
  return md.str();
}

std::string SensitivityTable(const Results& r) {
  if (r.sensitivity.empty()) return "Not run in --quick mode.\n";
  std::vector<Run> runs{r.main};
  runs.front().what = "as the file gives it";
  runs.insert(runs.end(), r.sensitivity.begin(), r.sensitivity.end());
  return "The scenario with one parameter changed at a time: the car's roll (the parameters "
         "that set the lower sway), gravity's overturning term, the car's start position, the "
         "input's taper:\n\n" +
         SweepTable(runs, "run");
}

std::string RoundOffTable(const Results& r) {
  if (r.roundoff.empty()) return "Not run in --quick mode.\n";
  std::ostringstream md;
  md << "From the entry window's state at t = " << F(r.roundoff_t0) << " s (the car on the viaduct, "
     << "shaking), a window of " << F(1e3 * r.roundoff_window) << " ms on the full coupled model. Error "
     << "of the window's change of the middle pier-top displacement ("
     << F(r.ref_pier_change, 3) << " m) and of the leading right wheel's d_y (" << F(r.ref_wheel_change, 3)
     << " m), relative to that change, against exact m3 at 1e-6 s (order 6):\n\n"
     << "| integrator | dt (s) | pier-top error | wheel d_y error | wall s |\n|---|---|---|---|---|\n";
  for (const RoundOffRow& row : r.roundoff)
    md << "| " << row.method << " | " << F(row.dt) << " | " << F(row.pier_error, 3) << " | "
       << F(row.wheel_error, 3) << " | " << F(row.wall_s, 3) << " |\n";
  md << "\nNewmark's update adds increments of order dt^2 a to a displacement of order 1e-3 m; "
        "its error stops falling with dt and grows as the rounding of those additions accumulates "
        "(the seed's §6.1). The exact scheme sums its increments with compensation (Kahan).\n";
  return md.str();
}

// a copy of the car file with `edit` applied, written beside the runs; its path.
std::string CarVariant(const fs::path& dir, const std::string& name,
                       const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json car = ReadJsonFile(kCar);
  edit(car);
  fs::create_directories(dir);
  const fs::path file = fs::absolute(dir / (name + ".json"));
  WriteTextFile(file, car.dump(2) + "\n");
  return file.string();
}

// the measured figures of the report (README, docs/scenario.md), diffed against
// verification/expected/scenario[_quick].json. a figure of an event that did not occur
// (no derailment: no time of it) is NaN, and a baseline that has it fails as missing.
verification::Figures ScenarioFigures(const Results& r) {
  verification::Figures f;
  const double nan = std::nan("");
  const auto count = [](const nlohmann::json& s, const char* key) {
    return s.contains(key) ? static_cast<double>(s[key].size()) : std::nan("");
  };
  const auto sequence = [&](const std::string& p, const nlohmann::json& s) {
    if (s.value("status", "") == "error") return;
    const FirstDerailment d = FirstDerail(s);
    f.push_back({p + "pier-top / input peak acceleration", Value(s, "pier_top_accel_ratio"), "-"});
    f.push_back({p + "max wheel rise over the rail",
                 s.contains("max_wheel_rise_m") ? Value(s, "max_wheel_rise_m") : nan, "m"});
    f.push_back({p + "max wheel lift", Value(s, "max_wheel_lift_m"), "m"});
    f.push_back({p + "max relative lateral displacement d_y", Value(s, "max_relative_lateral_displacement_m"), "m"});
    f.push_back({p + "first derailment time", d.t_s >= 0 ? d.t_s : nan, "s"});
    f.push_back({p + "derailed wheels", count(s, "derailed_wheels"), "-"});
    double touchdown = nan, first_impact = nan;
    for (const auto& e : Events(s, "touchdown_track"))
      if (d.t_s >= 0 && e["t_s"].get<double>() >= d.t_s) {
        touchdown = e["t_s"].get<double>();
        break;
      }
    const std::vector<nlohmann::json> impacts = Events(s, "guard_impact");
    if (!impacts.empty()) first_impact = impacts.front()["t_s"].get<double>();
    f.push_back({p + "first touchdown on the track after the derailment", touchdown, "s"});
    f.push_back({p + "guard impacts", static_cast<double>(impacts.size()), "-"});
    f.push_back({p + "first guard impact time", first_impact, "s"});
    f.push_back({p + "peak transverse guard force", Value(s, "max_guard_lateral_force_kN"), "kN"});
    f.push_back({p + "peak normal guard force", Value(s, "max_guard_force_kN"), "kN"});
    f.push_back({p + "returns to the rail", static_cast<double>(Events(s, "returned_to_rail").size()), "-"});
    f.push_back({p + "deviated", s.contains("deviated") ? (s["deviated"].get<bool>() ? 1.0 : 0.0) : nan, "-"});
    f.push_back({p + "max Q/P", Value(s, "max_Q_over_P"), "-"});
    f.push_back({p + "completed", s.value("status", "") == "ok" ? 1.0 : 0.0, "-"});
  };
  const nlohmann::json& m = r.main.summary;
  sequence("main: ", m);
  if (m.contains("pier_top_accel_ratio") && m["pier_top_accel_ratio"].contains("after_first_second"))
    f.push_back({"main: pier-top / input peak acceleration after the first second",
                 m["pier_top_accel_ratio"]["after_first_second"]["value"].get<double>(), "-"});
  if (m.contains("coupling"))
    f.push_back({"main: step halvings", static_cast<double>(m["coupling"].value("step_halvings", 0)), "-"});
  if (m.contains("structure_frequencies_hz") && !m["structure_frequencies_hz"].empty())
    f.push_back({"main: first structure frequency", m["structure_frequencies_hz"][0].get<double>(), "Hz"});
  for (const auto& [name, run] : {std::pair<std::string, const Run*>{"exact", &r.w_exact},
                                  {"newmark", &r.w_newmark}, {"ida", &r.w_ida}}) {
    if (name == "ida" && !r.have_ida) continue;
    const nlohmann::json& s = run->summary;
    f.push_back({"entry window, " + name + ": max d_y", Value(s, "max_relative_lateral_displacement_m"), "m"});
    f.push_back({"entry window, " + name + ": max wheel lift", Value(s, "max_wheel_lift_m"), "m"});
    f.push_back({"entry window, " + name + ": pier-top / input", Value(s, "pier_top_accel_ratio"), "-"});
  }
  if (r.quick) return f;
  sequence("dt / 2: ", r.half.summary);
  for (const DtRow& x : r.dt_rows) {
    f.push_back({"time-step study, dt " + F(x.dt) + ": first derailment", x.t_derail >= 0 ? x.t_derail : nan, "s"});
    f.push_back({"time-step study, dt " + F(x.dt) + ": peak guard normal force", x.peak_guard_N / 1e3, "kN"});
  }
  int derailing = 0, completed = 0, deviated = 0;
  for (const Run& x : r.amplitudes) {
    const bool d = x.summary.contains("derailed_wheels") && !x.summary["derailed_wheels"].empty();
    derailing += d;
    completed += d && x.summary["status"] == "ok";
    deviated += x.summary.value("deviated", false);
  }
  f.push_back({"amplitude sweep: derailing runs", static_cast<double>(derailing), "-"});
  f.push_back({"amplitude sweep: derailing runs that completed", static_cast<double>(completed), "-"});
  f.push_back({"amplitude sweep: deviated runs", static_cast<double>(deviated), "-"});
  for (const Run& x : r.amplitudes) sequence("amplitude " + x.what + ": ", x.summary);
  for (const Run& x : r.sensitivity) sequence("sensitivity, " + x.name + ": ", x.summary);
  for (const Run& x : r.frequencies) sequence("rigid track, " + x.what + ": ", x.summary);
  for (const RoundOffRow& row : r.roundoff)
    f.push_back({"round-off window, " + row.method + " at dt " + F(row.dt) + ": pier-top error",
                 row.pier_error, "-"});
  return f;
}

bool Derailed(const Run& x) {
  return x.summary.contains("derailed_wheels") && !x.summary["derailed_wheels"].empty();
}

// the full report's runs beyond the main one, the window's and dt / 2: IDA on the window,
// the amplitude sweep, the sensitivity variants and the rigid-track frequency scan
struct FullRuns {
  std::vector<std::string> variants;  // the sensitivity runs' names
  std::vector<double> scan;           // the rigid-track frequencies, Hz
};

FullRuns AddFullRuns(const nlohmann::json& base, const nlohmann::json& w, const fs::path& out,
                     VariantBatch& runs) {
  FullRuns full;
  nlohmann::json i = w;
  i["integrator"] = {{"method", "ida"}, {"rtol", 1e-6}, {"atol", 1e-9}};
  runs.Add("window_ida", "IDA, rtol 1e-6, atol 1e-9", i, out / "runs" / "window_ida");
  // every amplitude from 4 to 10 m/s^2: each derailing run must complete
  for (int a = 4; a <= 10; ++a) {
    nlohmann::json j = base;
    j["output"]["vtk_every_s"] = 0.0;
    j["ground_motion"]["sine"]["amplitude_m_s2"] = a;
    runs.Add("amplitude_" + std::to_string(a), std::to_string(a) + " m/s^2", j,
             out / "runs" / ("amplitude_" + std::to_string(a)));
  }
  // the car's roll, gravity's overturning term, the start position, the input's taper
  const fs::path cars = out / "runs" / "cars";
  const auto anti_roll = [&](double factor) {
    return CarVariant(cars, "anti_roll_x" + F(factor), [factor](nlohmann::json& c) {
      for (auto& car : c["cars"])
        car["secondary"]["anti_roll_N_m_per_rad"] =
            factor * car["secondary"]["anti_roll_N_m_per_rad"].get<double>();
    });
  };
  const std::string no_gravity =
      CarVariant(cars, "no_gravity_overturning", [](nlohmann::json& c) { c["gravity_overturning"] = false; });
  struct Variant {
    std::string name, what;
    std::function<void(nlohmann::json&)> set;
  };
  const std::vector<Variant> variants = {
      {"soft_roll_car", "the soft-roll car (data/trains/shinkansen_car_soft_roll.json)",
       [](nlohmann::json& j) { j["train"] = kSoftCar; }},
      {"anti_roll_half", "anti-roll bar x 0.5", [&](nlohmann::json& j) { j["train"] = anti_roll(0.5); }},
      {"anti_roll_double", "anti-roll bar x 2", [&](nlohmann::json& j) { j["train"] = anti_roll(2.0); }},
      {"no_gravity_overturning", "without gravity's overturning term",
       [&](nlohmann::json& j) { j["train"] = no_gravity; }},
      {"start_plus_4m", "the car starts 4 m (half a span) further ahead",
       [](nlohmann::json& j) { j["start"]["front_x_m"] = j["start"]["front_x_m"].get<double>() + 4.0; }},
      {"start_plus_20m", "the car starts 20 m further ahead",
       [](nlohmann::json& j) { j["start"]["front_x_m"] = j["start"]["front_x_m"].get<double>() + 20.0; }},
      {"taper_0_5s", "the sine with a 0.5 s cosine taper at each end",
       [](nlohmann::json& j) { j["ground_motion"]["sine"]["taper_s"] = 0.5; }},
  };
  for (const Variant& v : variants) {
    nlohmann::json j = base;
    j["output"]["vtk_every_s"] = 0.0;
    v.set(j);
    runs.Add(v.name, v.what, j, out / "runs" / v.name);
    full.variants.push_back(v.name);
  }
  // the car alone on rigid track, 0.5 ... 3 Hz at 5.4 m/s^2
  const nlohmann::json train_base = ReadJsonFile(kTrainStudy);
  full.scan = {0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0};
  for (const double f : full.scan) {
    nlohmann::json j = train_base;
    auto& sine = j["ground_motion"]["sine"];
    sine["frequency_hz"] = f;
    sine["amplitude_m_s2"] = 5.4;
    const double t_end = sine["start_s"].get<double>() + sine["waves"].get<double>() / f + 1.5;
    j["t_end_s"] = std::ceil(t_end * 10.0) / 10.0;
    runs.Add("scan_" + F(f), F(f) + " Hz", j, out / "runs" / ("frequency_" + F(f) + "Hz"), true);
  }
  return full;
}

// the full report's results from the batch and the side studies, and the time-step study
// on the first derailing run (in this process: it starts from that run's state shortly
// before the derailment), again when the side study's own run derailed elsewhere
void CollectFullRuns(VariantBatch& runs, const FullRuns& full, const nlohmann::json& base,
                     const Results& side, double side_t_derail, bool quiet, Results& r) {
  r.derailed_main = Derailed(r.main);
  r.half = runs.Get("half");
  r.have_half = true;
  r.w_ida = runs.Get("window_ida");
  r.have_ida = true;
  for (int a = 4; a <= 10; ++a) {
    r.amplitudes.push_back(runs.Get("amplitude_" + std::to_string(a)));
    if (!r.derailed_main && r.smallest_derailing_amplitude == 0.0 && Derailed(r.amplitudes.back())) {
      r.smallest_derailing_amplitude = a;
      r.derailing = r.amplitudes.back();
    }
  }
  for (const std::string& v : full.variants) r.sensitivity.push_back(runs.Get(v));
  for (const double f : full.scan) {
    r.scan_hz.push_back(f);
    r.frequencies.push_back(runs.Get("scan_" + F(f)));
  }
  const Run* derailing = r.derailed_main ? &r.main
                         : r.smallest_derailing_amplitude > 0 ? &r.derailing : nullptr;
  if (derailing) {
    const double t_d = FirstDerail(derailing->summary).t_s;
    if (r.derailed_main && side_t_derail >= 0 && DtStart(side_t_derail) == DtStart(t_d)) {
      r.dt_rows = side.dt_rows;  // from the same state as the main run's at t0
      r.dt_t0 = side.dt_t0;
      r.dt_window = side.dt_window;
    } else {
      if (!quiet && r.derailed_main)
        std::cerr << "railquake: verify scenario: the time-step study's own run derailed at "
                  << side_t_derail << " s, the main run at " << t_d
                  << " s: the study again, from the main run's state\n";
      nlohmann::json j = base;
      if (!r.derailed_main) j["ground_motion"]["sine"]["amplitude_m_s2"] = r.smallest_derailing_amplitude;
      DtStudy(j, t_d, 0.5, r, quiet);
    }
  }
  r.roundoff = side.roundoff;
  r.roundoff_t0 = side.roundoff_t0;
  r.roundoff_window = side.roundoff_window;
  r.ref_pier_change = side.ref_pier_change;
  r.ref_wheel_change = side.ref_wheel_change;
}

}  // namespace

int RunScenarioReport(const std::string& out_dir, bool quick, bool quiet, const std::string& baseline,
                      const std::string& study) {
  StudyFile() = study.empty() ? std::string(kScenarioStudy) : study;
  const nlohmann::json base = ReadJsonFile(StudyFile());
  const fs::path out(out_dir);
  Results r;
  r.quick = quick;
  // every run that needs no other run's result goes into one batch, run on all cores
  VariantBatch runs(out, quiet);
  const nlohmann::json w = Window(base, quick ? 0.6 : 1.2);
  if (quick) {
    runs.Add("main", "entry window, 0.6 s (quick)", w, out / "main");
  } else {
    runs.Add("main", "the scenario file", base, out / "main");
    nlohmann::json h = base;
    h["integrator"]["dt_s"] = base["integrator"]["dt_s"].get<double>() / 2;
    h["output"]["vtk_every_s"] = 0.0;
    runs.Add("half", "dt / 2", h, out / "runs" / "exact_half_dt");
  }
  // quick: the main run is this window (the same file, method and dt): it is not run twice
  if (!quick) runs.Add("window_exact", "exact m1, dt 1e-4 s", w, out / "runs" / "window_exact");
  {
    nlohmann::json n = w;
    n["integrator"] = {{"method", "newmark"}, {"dt_s", 1e-4}, {"force_rtol", 1e-8}};
    runs.Add("window_newmark", "Newmark (average acceleration), dt 1e-4 s", n,
             out / "runs" / "window_newmark");
  }
  const FullRuns full = quick ? FullRuns{} : AddFullRuns(base, w, out, runs);
  // the round-off study and the time-step study (which finds the first derailment itself)
  // need no run of the batch: they run beside it, in a thread of this process
  Results side;
  double side_t_derail = -1.0;
  std::exception_ptr side_error;
  std::thread side_thread;
  if (!quick) {
    if (!quiet)
      std::cerr << "railquake: verify scenario: the round-off and time-step studies run beside the "
                   "batch, in this process\n";
    g_side_cancel = false;
    side_thread = std::thread([&] {
      try {
        RoundOff(w, side, true);
        side_t_derail = DtStudy(base, -1.0, 0.5, side, true);
      } catch (...) {
        side_error = std::current_exception();
      }
    });
  }
  try {
    runs.RunAll();
  } catch (...) {
    g_side_cancel = true;
    if (side_thread.joinable()) side_thread.join();
    throw;
  }
  if (side_thread.joinable()) side_thread.join();
  if (side_error) std::rethrow_exception(side_error);

  r.main = runs.Get("main");
  if (quick) {
    r.w_exact = r.main;
    r.w_exact.what = "exact m1, dt 1e-4 s (the main run)";
  } else {
    r.w_exact = runs.Get("window_exact");
  }
  r.w_newmark = runs.Get("window_newmark");
  if (!quick) CollectFullRuns(runs, full, base, side, side_t_derail, quiet, r);
  const CheckSources sources = {{"the coupled scenario against other methods and itself at dt / 2",
                                 [&r] { return MakeChecks(r); }, quick ? kQuickChecks : kFullChecks}};
  const MarkdownSections sections = {
      {"the seed's §6.2 beside railquake", [&r] { return PaperTable(r); }},
      {"the same model by the reference integrators", [&r] { return IntegratorTable(r); }},
      {"convergence in dt (the whole run at dt / 2)", [&r] { return ConvergenceTable(r); }},
      {"impacts against the time step", [&r] { return DtTable(r); }},
      {"the seed scenario at 4 ... 10 m/s^2", [&r] { return AmplitudeTable(r); }},
      {"sensitivity to the car's roll parameters, the start position and the taper",
       [&r] { return SensitivityTable(r); }},
      {"where the car is most sensitive: 0.5 ... 3 Hz on rigid track", [&r] { return FrequencyTable(r); }},
      {"round-off at dt = 1e-5 ... 1e-7 on the full model", [&r] { return RoundOffTable(r); }},
  };
  ReportBaseline b;
  b.file = baseline.empty() ? verification::DefaultBaselineFile("scenario", quick) : baseline;
  b.figures = [&r] { return ScenarioFigures(r); };
  return RunChecksReport("The seed's §6.2 scenario: a Shinkansen car on the viaduct during the 1 Hz earthquake",
                         "scenario", "scenario_report.md", sources, out_dir, quiet, sections, b);
}

}  // namespace rq
