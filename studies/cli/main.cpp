// railquake: the command line.
//
//   railquake run STUDY.json [--set PTR=JSON ...] --out DIR [--quiet]
//   railquake batch BATCH.json --out DIR [--jobs N] [--case K] [--quiet]   (docs/batch.md)
//   railquake verify roundoff --out DIR [--quick] [--quiet] [--baseline FILE]
//   railquake verify structure --out DIR [--quiet] [--baseline FILE]
//   railquake verify train --out DIR [--quick] [--quiet] [--baseline FILE]
//   railquake verify scenario --out DIR [--quick] [--quiet] [--baseline FILE] [--study FILE]
//   railquake studies [--metrics]
//   railquake modes MODEL.json --out DIR [--modes N | --fmax HZ]
//   railquake optimize OPT.json --out DIR [--jobs N] [--quiet]
//   railquake bench [--quick]
//   railquake bench batch [--quick]
//   railquake bench sdof [--quick]
//   railquake bench jacobian [--quick]
//
// exit status: 0 done, 2 bad input (nothing written), 3 a step failed (what was
// computed is in DIR, summary.json says "failed"), 128 + N stopped by signal N (SIGTERM,
// SIGINT: nothing written, an earlier result in DIR untouched), 4 a verify report failed
// (a check failed or not exercised, a count of checks, a figure against its baseline),
// 1 anything else.
#include "railquake_config.h"
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cmath>
#include <iostream>

#include "core/verify.h"
#include "studies/batch/batch_bench.h"
#include "studies/batch/mpi_session.h"
#include "studies/batch/overrides.h"
#include "studies/cli/allocation_counter.h"
#include "studies/cli/batch_command.h"
#include "studies/cli/exit_status.h"
#include "studies/cli/optimize_command.h"
#include "studies/io/json_reader.h"
#include "studies/cli/modes_command.h"
#include "studies/output/stop_signal.h"
#include "studies/study_registry.h"
#include "studies/study_runner.h"
#include "verification/bench_jacobian.h"
#include "verification/bench_sdof.h"
#include "verification/bench_scenario.h"
#include "verification/bench_train.h"
#include "verification/bench_viaduct.h"
#include "verification/roundoff_study.h"
#include "verification/structure_report.h"
#include "verification/scenario_report.h"
#include "verification/train_report.h"

namespace {

// the heap allocation counter of `railquake bench jacobian`: the counting malloc of
// studies/cli/allocation_counter.cpp when it is compiled in (glibc only, and not under
// AddressSanitizer, which owns malloc: the bench then prints n/a)
rq::AllocationCounter Allocations() {
#ifdef RQ_COUNT_ALLOCATIONS
  return {&g_count_allocations, &g_allocations};
#else
  return {};
#endif
}

// a validator of a finite number in (lo, hi] (CLI11's PositiveNumber and Range let "nan"
// through)
CLI::Validator FiniteIn(double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || !std::isfinite(v) || !(v > lo && v <= hi))
          return "expected " + what + ", got " + s;
        return "";
      },
      what);
}

// the command line's values and subcommands, filled by CLI11's parse.
struct Commands {
  unsigned long long max_input_bytes = rq::Limits().max_file_bytes;
  std::string study_file, out_dir, baseline_file, scenario_file;
  bool quiet = false, quick = false, metrics = false;
  std::vector<std::string> sets;
  rq::BatchRequest batch_req;
  rq::ModesRequest modes_req;
  rq::OptimizeRequest opt_req;
  CLI::App* run = nullptr;
  CLI::App* batch = nullptr;
  CLI::App* roundoff = nullptr;
  CLI::App* structure = nullptr;
  CLI::App* train = nullptr;
  CLI::App* scenario = nullptr;
  CLI::App* studies = nullptr;
  CLI::App* modes = nullptr;
  CLI::App* optimize = nullptr;
  CLI::App* bench = nullptr;
  CLI::App* bench_batch = nullptr;
  CLI::App* bench_sdof = nullptr;
  CLI::App* bench_jacobian = nullptr;
};

// `run` and `batch`.
void AddRunCommands(CLI::App& app, Commands& c) {
  c.run = app.add_subcommand("run", "run a study file");
  c.run->add_option("study", c.study_file, "study JSON file")->required();
  c.run->add_option("--out", c.out_dir, "output folder")->required();
  c.run->add_flag("--quiet", c.quiet, "no progress bar");
  c.run->add_option("--set", c.sets,
                    "PTR=JSON: set the study's value at the JSON pointer PTR (repeatable; "
                    "a string needs its quotes: /integrator/method='\"newmark\"')");

  rq::BatchRequest& b = c.batch_req;
  c.batch = app.add_subcommand("batch", "run a batch of cases of a study (docs/batch.md)");
  c.batch->add_option("batch", b.batch_file, "batch JSON file")->required();
  c.batch->add_option("--out", b.out_dir, "output folder")->required();
  c.batch->add_option("--jobs", b.jobs, "cases at once (default: the cores)")
      ->check(CLI::PositiveNumber);
  c.batch->add_option("--case", b.case_id,
                      "run only this case (number from 1, or name): for Slurm arrays");
  c.batch->add_flag("--quiet", b.quiet, "no progress bar, no summary line");
}

// `verify roundoff | structure | train | scenario`.
void AddVerifyCommands(CLI::App& app, Commands& c) {
  auto* verify = app.add_subcommand("verify", "verification studies with independent answers");
  verify->require_subcommand(1);
  c.roundoff = verify->add_subcommand("roundoff", "seed §6.1: round-off at small dt (Fig. 7)");
  c.roundoff->add_option("--out", c.out_dir, "output folder")->required();
  c.roundoff->add_option("--baseline", c.baseline_file,
                       "the baseline to diff the figures against (default "
                       "verification/expected/roundoff[_quick].json)");
  c.roundoff->add_flag("--quick", c.quick, "a shorter matrix (dt down to 1e-6), for tests");
  c.roundoff->add_flag("--quiet", c.quiet, "no progress bar");
  c.structure = verify->add_subcommand(
      "structure", "finite elements, rail lines, springs and the viaduct against closed forms");
  c.structure->add_option("--out", c.out_dir, "output folder")->required();
  c.structure->add_option("--baseline", c.baseline_file,
                       "the baseline to diff the figures against (default "
                       "verification/expected/structure[_quick].json)");
  c.structure->add_flag("--quiet", c.quiet, "no progress lines");
  c.train = verify->add_subcommand(
      "train", "profiles, contact, creep, the train and the train on rigid track against independent answers");
  c.train->add_option("--out", c.out_dir, "output folder")->required();
  c.train->add_option("--baseline", c.baseline_file,
                       "the baseline to diff the figures against (default "
                       "verification/expected/train[_quick].json)");
  c.train->add_flag("--quick", c.quick, "shorter runs, for tests");
  c.train->add_flag("--quiet", c.quiet, "no progress lines");
  c.scenario = verify->add_subcommand(
      "scenario", "the seed's 6.2 scenario end to end, beside the paper, and against Newmark and IDA");
  c.scenario->add_option("--out", c.out_dir, "output folder")->required();
  c.scenario->add_option("--baseline", c.baseline_file,
                       "the baseline to diff the figures against (default "
                       "verification/expected/scenario[_quick].json)");
  c.scenario->add_flag("--quick", c.quick, "the entry window only, shortened, exact and Newmark");
  c.scenario->add_flag("--quiet", c.quiet, "no progress lines");
  c.scenario->add_option("--study", c.scenario_file,
                         "the scenario file in place of data/studies/paper_scenario.json");
}

// `studies`, `modes`, `optimize` and `bench [batch]`.
void AddToolCommands(CLI::App& app, Commands& c) {
  c.studies = app.add_subcommand("studies", "the study kinds of `run` and their named metrics");
  c.studies->add_flag("--metrics", c.metrics, "each kind's metrics: name, JSON pointer into summary.json");

  rq::ModesRequest& m = c.modes_req;
  c.modes = app.add_subcommand("modes", "natural modes of a structure model file");
  c.modes->add_option("model", m.model_file, "model JSON file (docs/model_file.md)")->required();
  c.modes->add_option("--out", m.out_dir, "output folder")->required();
  auto* n_opt = c.modes->add_option("--modes", m.n_modes, "number of lowest modes (10)")
                    ->check(CLI::Range(1, 100000));
  c.modes->add_option("--fmax", m.f_max_hz, "every mode up to this frequency, Hz")
      ->excludes(n_opt)
      ->check(FiniteIn(0.0, 1e12, "a frequency in Hz, finite and > 0"));

  rq::OptimizeRequest& o = c.opt_req;
  c.optimize = app.add_subcommand("optimize", "guard design: NLopt over a study's design variables, each point a batch of load cases (docs/optimize.md)");
  c.optimize->add_option("opt", o.opt_file, "optimisation JSON file")->required();
  c.optimize->add_option("--out", o.out_dir, "output folder (resumable)")->required();
  c.optimize->add_option("--jobs", o.jobs, "cases at once (default: OPT.json's jobs, else the cores)");
  c.optimize->add_flag("--quiet", o.quiet, "no progress lines");

  c.bench = app.add_subcommand("bench", "ns per step of every method (seed §6.1); viaduct modal analysis vs spans; a car on rigid track");
  c.bench->add_flag("--quick", c.quick, "fewer steps");
  c.bench_batch = c.bench->add_subcommand(
      "batch", "cases per hour of railquake batch (--jobs 1, 2; mpirun -n 2, 3) and the overhead per case");
  c.bench_batch->add_flag("--quick", c.quick, "fewer, shorter cases");
  c.bench_sdof = c.bench->add_subcommand(
      "sdof", "only the seed §6.1 table and the exact m=1 path against its hand-written loop");
  c.bench_sdof->add_flag("--quick", c.quick, "fewer steps");
  c.bench_jacobian = c.bench->add_subcommand(
      "jacobian", "the coupled Jacobian of the §6.2 model: ns and heap allocations per call (Newmark's Newton matrix; Newmark, IDA, CVODE steps)");
  c.bench_jacobian->add_flag("--quick", c.quick, "fewer calls");
}

// runs the parsed command; returns the exit status (exceptions go to main).
int Dispatch(const Commands& c) {
  const std::string& out_dir = c.out_dir;
  if (*c.run) {
    rq::batch::MpiSession mpi;  // MPI only under mpirun (a study kind that runs cases)
    std::vector<rq::batch::Override> overrides;
    for (const auto& s : c.sets) overrides.push_back(rq::batch::ParseSetArgument(s, c.study_file));
    rq::RunStudyFile(c.study_file, out_dir, c.quiet, overrides);
  }
  if (*c.batch) {
    rq::batch::MpiSession mpi;  // MPI only under mpirun
    return rq::RunBatchCommand(c.batch_req);
  }
  // a report fails (exit 4) on a failed or not exercised check, a count of checks other
  // than it expects, or a figure missing or beyond its baseline's tolerance
  const auto report = [&](const char* name, const char* file, int failures) {
    if (failures == 0) return 0;
    std::cerr << "railquake: verify " << name << ": " << failures
              << " failures: checks that FAIL or were not exercised, a count of checks other than "
                 "expected, or figures beyond the baseline (see "
              << out_dir << "/" << file << ")\n";
    return 4;
  };
  if (*c.roundoff)
    return report("roundoff", "roundoff.md",
                  rq::RunRoundoffStudy(out_dir, c.quick, c.quiet, c.baseline_file));
  if (*c.structure)
    return report("structure", "structure_report.md",
                  rq::RunStructureReport(out_dir, c.quiet, c.baseline_file));
  if (*c.train)
    return report("train", "train_report.md",
                  rq::RunTrainReport(out_dir, c.quick, c.quiet, c.baseline_file));
  if (*c.scenario)
    return report("scenario", "scenario_report.md",
                  rq::RunScenarioReport(out_dir, c.quick, c.quiet, c.baseline_file, c.scenario_file));
  if (*c.studies) std::cout << rq::StudyKindsHelp(c.metrics);
  if (*c.modes) rq::RunModesCommand(c.modes_req);
  if (*c.optimize) {
    rq::batch::MpiSession mpi;  // MPI only under mpirun
    return rq::RunOptimizeCommand(c.opt_req);
  }
  if (*c.bench && *c.bench_batch) {
    rq::batch::RunBatchBench(std::cout, c.quick);
  } else if (*c.bench && *c.bench_sdof) {
    rq::RunSdofBenchmark(std::cout, c.quick);
  } else if (*c.bench && *c.bench_jacobian) {
    rq::RunJacobianBench(std::cout, c.quick, Allocations());
  } else if (*c.bench) {
    rq::RunSdofBenchmark(std::cout, c.quick);
    rq::RunViaductBench(std::cout, c.quick);
    rq::RunTrainBench(std::cout, c.quick);
    rq::RunScenarioBench(std::cout, c.quick);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"railquake: high-speed train and railway structure during an earthquake"};
  app.set_version_flag("--version", std::string(RAILQUAKE_VERSION));
  app.require_subcommand(1);
  Commands c;
  app.add_option("--max-input-bytes", c.max_input_bytes,
                 "largest JSON input file read (default 64 MiB; docs/limits.md)")
      ->check(CLI::Range(1.0, 1e15));
  // the caps of studies/io/limits.h (docs/limits.md), each raised by its option
  rq::InputLimits& limits = rq::Limits();
  app.add_option("--max-steps", limits.max_steps,
                 "most integrator steps (or adaptive output samples) of a run (default 1e8)")
      ->check(FiniteIn(0.0, 9e15, "a number of steps in (0, 9e15]"));
  app.add_option("--max-output-bytes", limits.max_output_bytes,
                 "most bytes of history and VTK files one command writes (default 4 GiB)")
      ->check(CLI::Range(1.0, 1e18));
  app.add_option("--max-model-dofs", limits.max_model_dofs,
                 "most degrees of freedom of a structure model (default 1e6)")
      ->check(CLI::Range(1.0, 2e9));
  app.add_option("--max-speed-m-s", limits.max_speed_m_s,
                 "highest train speed in m/s (default 200, 720 km/h)")
      ->check(FiniteIn(0.0, 3e8, "a speed in m/s in (0, 3e8]"));
  AddRunCommands(app, c);
  AddVerifyCommands(app, c);
  // the study kinds of the registry: listed by `railquake studies` and in `run --help`
  c.run->footer("study kinds (\"study\" in the file; `railquake studies --metrics` for their metrics):\n" +
                rq::StudyKindsHelp(false));
  AddToolCommands(app, c);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  rq::Limits().max_file_bytes = c.max_input_bytes;
  // the input file of the command, for the errors only this level can name
  const std::string input = *c.run        ? c.study_file
                            : *c.batch    ? c.batch_req.batch_file
                            : *c.modes    ? c.modes_req.model_file
                            : *c.optimize ? c.opt_req.opt_file
                                          : std::string();
  rq::InstallStopHandlers();
  try {
    return Dispatch(c);
  } catch (...) {
    return rq::ExitStatusFor(std::current_exception(), input, std::cerr);
  }
}
