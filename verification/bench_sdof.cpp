#include "verification/bench_sdof.h"

#include <cstdio>

#include "verification/roundoff_study.h"

namespace rq {

void RunSdofBenchmark(std::ostream& out, bool quick) {
  const SdofProblem problem = SeedSdofProblem(true);
  struct Row {
    std::string name;
    IntegratorConfig cfg;
    double dt, horizon;
  };
  std::vector<Row> rows;
  auto add = [&](const std::string& name, IntegratorConfig c, double dt, double horizon) {
    c.dt_s = dt;
    rows.push_back({name, c, dt, horizon});
  };
  const double h_fast = quick ? 0.1 : 1.0;
  for (int m : {0, 1, 2, 3}) {
    IntegratorConfig c;
    c.method = "exact";
    c.exact.degree = m;
    add("exact m=" + std::to_string(m), c, 1e-6, h_fast);
  }
  {
    IntegratorConfig c;
    c.method = "exact";
    c.exact.degree = 1;
    add("exact m=1 (dt 1e-8)", c, 1e-8, quick ? 0.01 : 0.1);
  }
  for (NewmarkForm f : {NewmarkForm::kTotal, NewmarkForm::kIncremental, NewmarkForm::kAcceleration}) {
    IntegratorConfig c;
    c.method = "newmark";
    c.newmark.form = f;
    add("newmark " + ToString(f), c, 1e-6, h_fast);
  }
  {
    IntegratorConfig c;
    c.method = "cvode";
    c.cvode.fixed_step = true;
    add("cvode bdf fixed", c, 1e-6, quick ? 0.005 : 0.05);
    IntegratorConfig d;
    d.method = "ida";
    d.ida.fixed_step = true;
    add("ida fixed", d, 1e-6, quick ? 0.005 : 0.05);
  }
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %10s %12s %12s %10s %12s\n", "method", "dt_s", "steps",
                "wall_s", "ns/step", "fevals/step");
  out << "railquake bench: seed §6.1 with contact (1 dof), one core\n" << line;
  for (const auto& r : rows) {
    RoundoffRunOptions opt;
    opt.horizon_s = r.horizon;
    opt.sample_every_s = r.horizon / 10;
    const RoundoffRun run = RunRoundoffCase(problem, r.cfg, r.cfg.method, opt, nullptr);
    const double ns = run.steps > 0 ? run.wall_s / run.steps * 1e9 : 0;
    std::snprintf(line, sizeof line, "%-24s %10.0e %12lld %12.3f %10.1f %12.2f%s\n", r.name.c_str(),
                  r.dt, run.steps, run.wall_s, ns,
                  run.steps > 0 ? double(run.force_evals) / run.steps : 0.0,
                  run.ok ? "" : "  (failed)");
    out << line << std::flush;
  }
}

}  // namespace rq
