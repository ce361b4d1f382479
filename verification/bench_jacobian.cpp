#include "railquake_config.h"
#include "verification/bench_jacobian.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "solvers/newmark_algebra.h"
#include "studies/io/json_reader.h"
#include "studies/scenario_study.h"
#include "verification/bench_clock.h"

namespace rq {

namespace {

// min CPU seconds over reps of body(), and the heap allocations of its last run (-1: not
// counted).
struct Timing {
  double cpu_s = std::numeric_limits<double>::infinity();
  long allocations = -1;
};

Timing Time(int reps, const AllocationCounter& ac, const std::function<void()>& body) {
  Timing t;
  for (int r = 0; r < reps; ++r) {
    if (ac.on != nullptr) {
      *ac.count = 0;
      *ac.on = true;
    }
    const double c0 = bench::CpuNow();
    body();
    const double c = bench::CpuNow() - c0;
    if (ac.on != nullptr) {
      *ac.on = false;
      t.allocations = ac.count->load();
    }
    t.cpu_s = std::min(t.cpu_s, c);
  }
  return t;
}

void Row(std::ostream& out, const char* what, const Timing& t, long calls, const std::string& note) {
  char line[320];
  char alloc[32] = "n/a";
  if (t.allocations >= 0)
    std::snprintf(alloc, sizeof alloc, "%.1f", static_cast<double>(t.allocations) / calls);
  std::snprintf(line, sizeof line, "%-44s %7ld %14.0f %12s  %s\n", what, calls,
                1e9 * t.cpu_s / calls, alloc, note.c_str());
  out << line << std::flush;
}

}  // namespace

void RunJacobianBench(std::ostream& out, bool quick, const AllocationCounter& ac) {
  const std::string study_file = RAILQUAKE_SOURCE_DIR "/data/studies/paper_scenario.json";
  const int reps = quick ? 3 : 7;
  nlohmann::json root = ReadJsonFile(study_file);
  root["output"]["vtk_every_s"] = 0.0;
  const ScenarioStudy s = ParseScenarioStudy(root, study_file);
  ScenarioModel m = BuildScenario(s, true);
  const coupled::TrainOnStructure& model = m.coupled;
  const SecondOrderSystem& sys = *model.system;
  const double dt = 1e-4;

  // two states of a Newmark run (acceleration form) with the car on the viaduct
  IntegratorConfig nm;
  nm.method = "newmark";
  nm.dt_s = dt;
  nm.newmark.force_rtol = 1e-8;
  const int64_t warm = quick ? 20 : 100;
  State a = model.InitialState(0.0, dt);
  {
    auto integ = MakeScenarioIntegrator(nm, model);
    integ->Initialize(sys, a);
    integ->AdvanceTo(a, warm);
  }
  State b = a;
  {
    auto integ = MakeScenarioIntegrator(nm, model);
    integ->Initialize(sys, b);
    integ->AdvanceTo(b, warm + 1);
  }
  Triplets tq, tv;
  sys.AddJacobianTriplets(a.time(), a.q, a.v, a.history, tq, tv);
  out << "\njacobian: the seed's 6.2 model (data/studies/paper_scenario.json), " << sys.size()
      << " dofs, the car on the viaduct at t = " << a.time() << " s: " << tq.size()
      << " df/dq and " << tv.size() << " df/dv triplets; CPU ns per call (min of " << reps
      << " runs), heap allocations per call\n";
  char line[320];
  std::snprintf(line, sizeof line, "%-44s %7s %14s %12s\n", "", "calls", "ns/call", "allocs/call");
  out << line;

  // the terms' triplets alone, into lists that keep their capacity
  const long n_trip = quick ? 200 : 2000;
  Row(out, "force terms' Jacobian triplets", Time(reps, ac, [&] {
        for (long k = 0; k < n_trip; ++k) {
          const State& x = (k % 2 == 0) ? a : b;
          tq.clear();
          tv.clear();
          sys.AddJacobianTriplets(x.time(), x.q, x.v, x.history, tq, tv);
        }
      }), n_trip, "");

  // the terms' forces, for the allocations of the steps below that are not the Jacobian's
  Vector f(sys.size());
  Row(out, "force terms' forces (SecondOrderSystem::Force)", Time(reps, ac, [&] {
        for (long k = 0; k < n_trip; ++k) {
          const State& x = (k % 2 == 0) ? a : b;
          sys.Force(x.time(), x.q, x.v, x.history, f);
        }
      }), n_trip, "");

  // Newmark's Newton matrix at a and b in turn: every call refactors, the pattern unchanged
  {
    detail::SparseAlgebra la(sys, detail::MakeFormMatrix(nm.newmark, dt));
    la.Jacobian(a.time(), a.q, a.v, a.history);
    la.Jacobian(b.time(), b.q, b.v, b.history);
    const long n_jac = quick ? 20 : 100;
    bool ok = true;
    const Timing t = Time(reps, ac, [&] {
      for (long k = 0; k < n_jac; ++k) {
        const State& x = (k % 2 == 0) ? a : b;
        ok = la.Jacobian(x.time(), x.q, x.v, x.history) && ok;
      }
    });
    Row(out, "newmark Newton matrix + refactorisation", t, n_jac,
        std::string(la.UsesLdlt() ? "LDLT" : "LU") + (ok ? "" : " (singular)"));
  }

  // whole grid steps from a
  struct Method {
    const char* name;
    IntegratorConfig cfg;
    int64_t warm, steps;
  };
  IntegratorConfig ida;
  ida.method = "ida";
  ida.dt_s = s.every_s;
  ida.ida.sparse = true;
  IntegratorConfig cv;
  cv.method = "cvode";
  cv.dt_s = s.every_s;
  cv.cvode.sparse = true;
  const Method methods[] = {
      {"newmark steps (acceleration form)", nm, 2, quick ? 10 : 50},
      {"ida steps (sparse)", ida, 2, quick ? 2 : 10},
      {"cvode steps (bdf, sparse)", cv, 2, quick ? 2 : 10},
  };
  for (const Method& me : methods) {
    State x0 = a;
    x0.t0 = a.time();
    x0.n = 0;
    x0.h = me.cfg.dt_s;
    Timing t;
    IntegratorStats st;
    for (int r = 0; r < reps; ++r) {
      State x = x0;
      auto integ = MakeIntegrator(me.cfg);
      integ->Initialize(sys, x);
      integ->AdvanceTo(x, me.warm);  // workspaces sized, first factorisations made
      const IntegratorStats before = integ->stats();
      const Timing one = Time(1, ac, [&] { integ->AdvanceTo(x, me.warm + me.steps); });
      const IntegratorStats& after = integ->stats();
      st.steps = after.steps - before.steps;
      st.jacobian_evals = after.jacobian_evals - before.jacobian_evals;
      st.iterations = after.iterations - before.iterations;
      t.cpu_s = std::min(t.cpu_s, one.cpu_s);
      t.allocations = one.allocations;
    }
    char note[160];
    std::snprintf(note, sizeof note, "%lld internal steps, %lld iterations, %lld Jacobians%s",
                  static_cast<long long>(st.steps), static_cast<long long>(st.iterations),
                  static_cast<long long>(st.jacobian_evals),
                  t.allocations >= 0 && st.jacobian_evals > 0
                      ? (", allocations / Jacobians " +
                         std::to_string(t.allocations / st.jacobian_evals))
                            .c_str()
                      : "");
    Row(out, me.name, t, static_cast<long>(me.steps), note);
  }
}

}  // namespace rq
