#include "verification/roundoff_study.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "studies/output/output_dir.h"
#include "studies/output/plot_script.h"
#include "studies/output/progress.h"
#include "studies/run_loop.h"
#include "studies/sdof_study.h"
#include "verification/baseline.h"
#include "verification/check.h"

namespace rq {
namespace {

struct MethodSpec {
  IntegratorConfig config;
  std::string family;
  std::string label;  // for people
};

std::vector<MethodSpec> FixedStepMethods() {
  std::vector<MethodSpec> m;
  for (int degree : {1, 3}) {
    IntegratorConfig c;
    c.method = "exact";
    c.exact.degree = degree;
    m.push_back({c, "exact", "exact (m=" + std::to_string(degree) + ")"});
  }
  {
    // the same scheme without the compensated state update: what Kahan summation buys
    IntegratorConfig c;
    c.method = "exact";
    c.exact.degree = 1;
    c.exact.compensated = false;
    m.push_back({c, "exact", "exact (m=1), plain summation"});
  }
  for (NewmarkForm form : {NewmarkForm::kTotal, NewmarkForm::kIncremental, NewmarkForm::kAcceleration}) {
    IntegratorConfig c;
    c.method = "newmark";
    c.newmark.form = form;
    m.push_back({c, "newmark", "Newmark avg. accel., " + ToString(form) + " form"});
  }
  {
    IntegratorConfig c;
    c.method = "cvode";
    c.cvode.fixed_step = true;
    m.push_back({c, "cvode", "CVODE BDF, fixed step"});
  }
  {
    IntegratorConfig c;
    c.method = "ida";
    c.ida.fixed_step = true;
    m.push_back({c, "ida", "IDA, fixed step"});
  }
  return m;
}

std::vector<MethodSpec> AdaptiveMethods() {
  std::vector<MethodSpec> m;
  IntegratorConfig c;
  c.method = "cvode";
  c.cvode.rtol = 1e-10;
  c.cvode.atol = 1e-12;
  m.push_back({c, "cvode", "CVODE BDF adaptive (rtol 1e-10, atol 1e-12)"});
  IntegratorConfig d;
  d.method = "ida";
  d.ida.rtol = 1e-10;
  d.ida.atol = 1e-12;
  m.push_back({d, "ida", "IDA adaptive (rtol 1e-10, atol 1e-12)"});
  return m;
}

std::string Sci(double v, int digits = 2) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  return buf;
}

std::string DtName(double dt) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", dt);
  return buf;
}

}  // namespace

RoundoffRun RunRoundoffCase(const SdofProblem& problem, const IntegratorConfig& config,
                            const std::string& family, const RoundoffRunOptions& opt,
                            std::vector<std::array<double, 3>>* trace) {
  RoundoffRun run;
  run.method = config.Label();
  run.family = family;
  run.case_name = problem.contact ? "contact" : "free";
  run.dt_s = config.fixed_grid() ? config.dt_s : 0.0;
  run.horizon_s = opt.horizon_s;

  const SecondOrderSystem sys = BuildSdofSystem(problem);
  const SdofReference ref(problem, opt.horizon_s);
  const bool fixed = config.fixed_grid();
  const double grid = fixed ? config.dt_s : opt.sample_every_s;
  const int64_t n_end = WholeSteps(opt.horizon_s, grid, "horizon_s");
  const int64_t stride =
      fixed ? std::max<int64_t>(1, std::llround(opt.sample_every_s / config.dt_s)) : 1;
  State state = MakeState(1, 0.0, grid);
  state.q[0] = problem.x0_m;
  state.v[0] = problem.v0_m_s;
  auto integrator = MakeIntegrator(config);
  double max_err = 0;
  auto on_sample = [&](const State& s) {
    const double t = s.time();
    const double xr = ref.x(t);
    const double err = std::fabs(s.q[0] - xr);
    if (!(err <= max_err)) max_err = std::isfinite(err) ? std::max(max_err, err) : INFINITY;
    if (trace) trace->push_back({t, s.q[0], xr});
  };
  const auto t0 = std::chrono::steady_clock::now();
  try {
    integrator->Initialize(sys, state);
    RunOnGrid(*integrator, state, n_end, stride, on_sample, nullptr);
  } catch (const StepFailure& e) {
    run.ok = false;
    run.message = e.what();
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.max_abs_error_m = max_err;
  if (run.ok && !std::isfinite(max_err)) {
    run.ok = false;
    run.message = "the solution is not finite";
  }
  const auto& st = integrator->stats();
  run.steps = st.steps;
  run.iterations = st.iterations;
  run.force_evals = st.force_evals;
  run.events = st.events;
  return run;
}

namespace {

// every run as summary JSON (roundoff.json's "runs")
nlohmann::json RunsJson(const std::vector<RoundoffRun>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json j = {{"method", r.method},       {"label", r.label},
                        {"family", r.family},       {"case", r.case_name},
                        {"horizon_s", r.horizon_s}, {"status", r.ok ? "ok" : "failed"},
                        {"message", r.message},     {"steps", r.steps},
                        {"iterations", r.iterations}, {"force_evaluations", r.force_evals},
                        {"events_located", r.events}, {"wall_s", r.wall_s}};
    j["dt_s"] = r.dt_s > 0 ? nlohmann::json(r.dt_s) : nlohmann::json(nullptr);
    j["max_abs_error_m"] = std::isfinite(r.max_abs_error_m) ? nlohmann::json(r.max_abs_error_m)
                                                              : nlohmann::json(nullptr);
    out.push_back(j);
  }
  return out;
}

// the report's head and its error tables, a column per dt and a row per method
void ErrorTables(std::ostream& md, const std::vector<RoundoffRun>& runs, const std::vector<double>& dts,
                 const std::vector<MethodSpec>& methods, double horizon, double sundials_max_steps) {
  md << "# Round-off study: seed §6.1 (Fig. 7)\n\n"
     << "Unit mass, omega = 2 pi/10 rad/s, damping ratio h = 0.1, gravity force g = 9.8 N, "
        "contact spring K = 5e3 N/m beyond the gap G = 0.03 m, starting at rest. "
        "Reference: the piecewise closed-form solution (each phase a linear SDOF under a "
        "constant load, switching times by root-finding on the analytic solution, in long "
        "double; `verification/sdof_reference.h`). Error = max |x - x_ref| over samples every "
        "1 ms (every step where dt > 1 ms) on [0, horizon].\n\n"
     << "Horizon: " << horizon << " s for the exact and Newmark runs; the fixed-step SUNDIALS "
     << "runs stop after " << sundials_max_steps << " steps (horizon = min(1 s, "
     << sundials_max_steps << " dt)), as the 'horizon' column says.\n\n";
  for (const std::string case_name : {"contact", "free"}) {
    md << "## " << (case_name == "contact" ? "With the contact force H" : "Without the contact force")
       << "\n\n| method | horizon at smallest dt |";
    for (double dt : dts) md << " dt = " << DtName(dt) << " |";
    md << "\n|---|---|";
    for (size_t i = 0; i < dts.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& spec : methods) {
      IntegratorConfig cfg = spec.config;
      const std::string label = cfg.Label();
      double h_small = 0;
      std::ostringstream row;
      for (double dt : dts)
        for (const auto& r : runs)
          if (r.case_name == case_name && r.method == label && r.dt_s == dt) {
            row << " " << (r.ok ? Sci(r.max_abs_error_m) : std::string("failed")) << " |";
            h_small = r.horizon_s;
          }
      md << "| " << spec.label << " (`" << label << "`) | " << h_small << " s |" << row.str() << "\n";
    }
    md << "\n";
    for (const auto& r : runs)
      if (r.case_name == case_name && r.dt_s == 0)
        md << "- " << r.label << ": max error " << (r.ok ? Sci(r.max_abs_error_m) : "failed")
           << " over " << r.horizon_s << " s in " << r.steps << " steps.\n";
    md << "\n";
  }
}

// what was measured, in words, derived from the numbers of the tables
void MeasuredInWords(std::ostream& md, const std::vector<RoundoffRun>& runs,
                     const std::vector<MethodSpec>& methods) {
  md << "## What was measured\n\n";
  for (const std::string case_name : {"contact", "free"}) {
    for (const auto& spec : methods) {
      const std::string label = IntegratorConfig(spec.config).Label();
      std::vector<const RoundoffRun*> rs;
      for (const auto& r : runs)
        if (r.case_name == case_name && r.method == label && r.dt_s > 0) rs.push_back(&r);
      if (rs.empty()) continue;
      const RoundoffRun* best = nullptr;
      for (const auto* r : rs)
        if (r->ok && (!best || r->max_abs_error_m < best->max_abs_error_m)) best = r;
      const RoundoffRun* last = rs.back();
      md << "- " << case_name << ", " << spec.label << ": ";
      if (!best) {
        md << "failed at every dt (" << rs.front()->message << ").\n";
        continue;
      }
      md << "smallest error " << Sci(best->max_abs_error_m) << " at dt = " << DtName(best->dt_s);
      if (last->ok && last != best && last->max_abs_error_m > 10 * best->max_abs_error_m)
        md << "; at dt = " << DtName(last->dt_s) << " the error is " << Sci(last->max_abs_error_m)
           << ", " << Sci(last->max_abs_error_m / std::max(best->max_abs_error_m, 1e-300), 1)
           << " times larger: round-off grows as dt shrinks";
      else if (last->ok)
        md << "; at the smallest dt = " << DtName(last->dt_s) << " it is " << Sci(last->max_abs_error_m)
           << " (no growth by round-off beyond 10x)";
      else
        md << "; at dt = " << DtName(last->dt_s) << " it failed: " << last->message;
      // observed order between the two largest steps (the truncation regime), when both
      // errors are clear of round-off (> 1e-13 m, a hundred ulps of x at 5 m)
      const RoundoffRun* r0 = nullptr;
      const RoundoffRun* r1 = nullptr;
      for (size_t i = 0; i + 1 < rs.size() && !r0; ++i)
        if (rs[i]->ok && rs[i + 1]->ok) {
          r0 = rs[i];
          r1 = rs[i + 1];
        }
      if (r0 && r0->max_abs_error_m > 1e-13 && r1->max_abs_error_m > 1e-13) {
        const double p = std::log10(r0->max_abs_error_m / r1->max_abs_error_m) /
                         std::log10(r0->dt_s / r1->dt_s);
        md << "; observed order between dt = " << DtName(r0->dt_s) << " and " << DtName(r1->dt_s)
           << ": " << Sci(p, 1);
      } else if (r0) {
        md << "; already at round-off level at the largest steps (<= 1e-13 m): no order to observe";
      }
      md << ".\n";
    }
  }
}

// the acceptance figures of the foundation issue, checked on the runs
verification::Checks AcceptanceChecks(const std::vector<RoundoffRun>& runs, const std::vector<double>& dts,
                                      bool quick) {
  auto worst = [&](const std::string& method, const std::string& case_name, double dt_min,
                   double dt_max, int* count) {
    double w = 0;
    *count = 0;
    for (const auto& r : runs)
      if (r.method == method && r.case_name == case_name && r.dt_s >= dt_min * 0.999 &&
          r.dt_s <= dt_max * 1.001) {
        w = std::max(w, r.ok ? r.max_abs_error_m : INFINITY);
        ++*count;
      }
    return w;
  };
  // the acceptance checks: without contact over dt 1e-3 ... 1e-8 (quick: to 1e-5), with
  // contact over 1e-6 ... 1e-8 (not in the quick matrix, which stops at 1e-5: there the
  // report expects only the two checks without contact). a range without a run is not
  // exercised and fails; a failed run counts as an infinite error.
  verification::Checks checks;
  for (const std::string method : {"exact-m1", "exact-m3"}) {
    int n_free = 0, n_contact = 0;
    const double w_free = worst(method, "free", 1e-8, 1e-3, &n_free);
    verification::Check c{"roundoff", "`" + method + "` without contact, dt 1e-3 ... " + DtName(dts.back()) +
                                          ": worst error",
                          "piecewise closed-form reference (sdof_reference.h), within 1e-10 m", w_free, 0.0,
                          1e-10, true, "m"};
    c.exercised = n_free > 0;
    checks.push_back(c);
    if (quick) continue;
    const double w_contact = worst(method, "contact", 1e-8, 1e-6, &n_contact);
    verification::Check k{"roundoff", "`" + method + "` with contact, dt 1e-6 ... 1e-8: worst error",
                          "piecewise closed-form reference (sdof_reference.h), within 1e-9 m", w_contact, 0.0,
                          1e-9, true, "m"};
    k.exercised = n_contact > 0;
    checks.push_back(k);
  }
  return checks;
}

// the seed's claims for Newmark at dt 1e-6 and 1e-8 against the runs
void AgainstThePaper(std::ostream& md, const std::vector<RoundoffRun>& runs, double horizon) {
  double peak_contact = 0, peak_free = 0;
  {
    const SdofReference rc(SeedSdofProblem(true), horizon), rf(SeedSdofProblem(false), horizon);
    for (int k = 0; k <= 10000; ++k) {
      peak_contact = std::max(peak_contact, std::fabs(rc.x(k * horizon / 10000)));
      peak_free = std::max(peak_free, std::fabs(rf.x(k * horizon / 10000)));
    }
  }
  md << "\n## Against the paper\n\n"
     << "The seed (§6.1) says the exact scheme gives the exact solution at dt = 1e-6 and 1e-8, "
        "and that Newmark fails by round-off at both steps, with and without H. Measured here:\n\n";
  for (const std::string case_name : {"contact", "free"}) {
    for (const std::string method : {"newmark-total", "newmark-incremental", "newmark-acceleration"}) {
      double best = INFINITY, e6 = NAN, e8 = NAN;
      for (const auto& r : runs) {
        if (r.method != method || r.case_name != case_name || !r.ok) continue;
        best = std::min(best, r.max_abs_error_m);
        if (r.dt_s == 1e-6) e6 = r.max_abs_error_m;
        if (r.dt_s == 1e-8) e8 = r.max_abs_error_m;
      }
      if (!std::isfinite(best)) continue;
      // "fails" as the paper's figure would show it: an error of more than 0.1 % of the
      // peak displacement, with round-off (not truncation) as its cause, i.e. more than
      // 100 times the method's own best error at a larger step
      const double peak = case_name == "contact" ? peak_contact : peak_free;
      md << "- " << case_name << ", `" << method << "`: best error " << Sci(best) << " m";
      for (auto [dt, e] : {std::pair{1e-6, e6}, std::pair{1e-8, e8}}) {
        if (std::isnan(e)) continue;
        md << "; at dt = " << DtName(dt) << ": " << Sci(e) << " m = " << Sci(100 * e / peak, 1)
           << " % of the peak, ";
        if (e > 100 * best && e > 1e-3 * peak)
          md << "fails by round-off, as the paper says";
        else if (e > 100 * best)
          md << "round-off grows (" << Sci(e / best, 1) << " x its best) but stays below 0.1 % of the peak: not a visible failure";
        else
          md << "does not fail, unlike the paper's claim";
      }
      md << ".\n";
    }
  }
  md << "\n"
     << "![Fig. 7](fig7_displacement.png)\n\n![error vs dt](error_vs_dt.png)\n";
}

// every run's error is a figure, diffed against the baseline
verification::Figures RoundoffFigures(const std::vector<RoundoffRun>& runs) {
  verification::Figures figures;
  for (const auto& r : runs) {
    const std::string run =
        r.case_name + ", " + r.method + (r.dt_s > 0 ? ", dt " + DtName(r.dt_s) : std::string(", adaptive"));
    figures.push_back({run + ": max error", r.ok ? r.max_abs_error_m : std::nan(""), "m"});
    figures.push_back({run + ": completed", r.ok ? 1.0 : 0.0, "-"});
  }
  return figures;
}

// every case of the study: each fixed-step method at each dt and each adaptive one, with
// and without the contact; the exact m1 and Newmark (total) runs at trace_dts also write
// their trace (a CSV in the stage, listed in `traces`)
std::vector<RoundoffRun> RunCases(const std::vector<double>& dts, const std::vector<MethodSpec>& methods,
                                  double horizon, double sundials_max_steps, const std::vector<double>& trace_dts,
                                  OutputStage& stage, nlohmann::json& traces, bool quiet) {
  std::vector<RoundoffRun> runs;
  const auto adaptive = AdaptiveMethods();
  const size_t total = 2 * (dts.size() * methods.size() + adaptive.size());
  size_t done = 0;
  Progress progress("verify roundoff", !quiet);

  for (bool contact : {true, false}) {
    const SdofProblem problem = SeedSdofProblem(contact);
    auto record = [&](const MethodSpec& spec, IntegratorConfig cfg, RoundoffRunOptions opt,
                      bool trace_it) {
      std::vector<std::array<double, 3>> trace;
      RoundoffRun r = RunRoundoffCase(problem, cfg, spec.family, opt, trace_it ? &trace : nullptr);
      r.label = spec.label;
      if (trace_it) {
        const std::string file =
            "trace_" + r.case_name + "_" + r.method + "_" + DtName(cfg.dt_s) + ".csv";
        FILE* f = std::fopen(stage.File(file).c_str(), "w");
        if (!f) throw std::runtime_error("cannot write " + stage.File(file).string());
        std::fprintf(f, "t,x,x_ref\n");
        for (const auto& row : trace) std::fprintf(f, "%.17g,%.17g,%.17g\n", row[0], row[1], row[2]);
        std::fclose(f);
        traces.push_back(
            {{"case", r.case_name}, {"dt_s", cfg.dt_s}, {"method", r.method}, {"file", file}});
      }
      runs.push_back(r);
      ++done;
      progress.Update(static_cast<double>(done) / static_cast<double>(total));
    };
    for (double dt : dts) {
      for (const auto& spec : methods) {
        IntegratorConfig cfg = spec.config;
        cfg.dt_s = dt;
        RoundoffRunOptions opt;
        opt.horizon_s = horizon;
        if (spec.family == "cvode" || spec.family == "ida")
          opt.horizon_s = std::min(horizon, sundials_max_steps * dt);
        opt.sample_every_s = std::min(1e-3, opt.horizon_s / 100.0);
        opt.sample_every_s = std::max(opt.sample_every_s, dt);
        bool trace_it = false;
        for (double tdt : trace_dts)
          if (dt == tdt && (cfg.Label() == "exact-m1" || cfg.Label() == "newmark-total"))
            trace_it = true;
        record(spec, cfg, opt, trace_it);
      }
    }
    for (const auto& spec : adaptive) {
      RoundoffRunOptions opt;
      opt.horizon_s = horizon;
      record(spec, spec.config, opt, false);
    }
  }
  progress.Done();
  return runs;
}

}  // namespace

int RunRoundoffStudy(const std::string& out_dir, bool quick, bool quiet, const std::string& baseline) {
  OutputStage stage(out_dir);
  const std::vector<double> dts = quick ? std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5}
                                        : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5,
                                                              1e-6, 1e-7, 1e-8};
  const double horizon = 1.0;
  // the SUNDIALS solvers cost about a microsecond a step: their fixed-step runs stop
  // after this many steps (the horizon is then shorter, and says so)
  const double sundials_max_steps = quick ? 2e4 : 2e5;
  const std::vector<double> trace_dts = {1e-6, 1e-8};

  nlohmann::json out;
  const SdofProblem seed_contact = SeedSdofProblem(true);
  out["problem"] = {{"omega_rad_s", seed_contact.omega_rad_s},
                    {"damping_ratio", seed_contact.damping_ratio},
                    {"gravity_N", seed_contact.gravity_N},
                    {"contact_stiffness_N_per_m", seed_contact.stiffness_N_per_m},
                    {"gap_m", seed_contact.gap_m},
                    {"x0_m", seed_contact.x0_m},
                    {"v0_m_s", seed_contact.v0_m_s}};
  out["horizon_s"] = horizon;
  out["sample_every_s"] = 1e-3;
  out["traces"] = nlohmann::json::array();
  const auto methods = FixedStepMethods();
  const std::vector<RoundoffRun> runs =
      RunCases(dts, methods, horizon, sundials_max_steps, trace_dts, stage, out["traces"], quiet);

  out["runs"] = RunsJson(runs);

  // the report in words and tables
  std::ostringstream md;
  ErrorTables(md, runs, dts, methods, horizon, sundials_max_steps);

  MeasuredInWords(md, runs, methods);
  const verification::Checks checks = AcceptanceChecks(runs, dts, quick);
  const int expected_checks = quick ? 2 : 4;
  int failed = 0;
  md << "\n## Checks\n\n| check | reference | worst error | limit | |\n|---|---|---|---|---|\n";
  for (const verification::Check& c : checks) {
    failed += c.Passed() ? 0 : 1;
    md << "| " << c.name << " | " << c.reference << " | " << Sci(c.computed) << " m | abs. " << Sci(c.limit)
       << " | " << (c.Passed() ? "PASS" : c.Exercised() ? "**FAIL**" : "**FAIL (not exercised)**") << " |\n";
  }
  const int k_checks = static_cast<int>(checks.size());
  md << "\nchecks: " << k_checks << " of " << expected_checks
     << (k_checks == expected_checks ? "" : " **FAIL**") << "; " << k_checks - failed << " of "
     << k_checks << " pass.\n";
  const int checks_passed = k_checks - failed;
  if (k_checks != expected_checks) ++failed;
  AgainstThePaper(md, runs, horizon);

  const verification::Figures figures = RoundoffFigures(runs);
  const verification::BaselineDiff diff = verification::DiffBaseline(
      figures, baseline.empty() ? verification::DefaultBaselineFile("roundoff", quick) : baseline);
  md << "\n## The measured figures against their baseline\n\n" << diff.Markdown();
  failed += diff.Failed();
  WriteTextFile(stage.File("roundoff.json"), out.dump(2) + "\n");
  WriteTextFile(stage.File("roundoff.md"), md.str());
  WriteTextFile(stage.File("figures.json"), verification::FiguresJson(figures));
  std::string why;
  if (RunPlotScript("plot_roundoff.py", stage.stage(), &why) != 0)
    std::cerr << "railquake: warning: figures not made: " << why << "\n";
  stage.Commit();
  if (!quiet) std::cerr << "railquake: roundoff report -> " << out_dir << "/roundoff.md\n";
  std::cout << "railquake verify roundoff: checks: " << k_checks << " of " << expected_checks << "; "
            << checks_passed << " of " << k_checks
            << " pass\n"
            << diff.Markdown();
  return failed;
}

}  // namespace rq
