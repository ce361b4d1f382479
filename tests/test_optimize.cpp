// guard design (`railquake optimize`, studies/optimize/): NLopt through the wrapper on a
// closed-form problem with a constraint, the scaling of the variables, the evaluator with a
// fake case executor whose cases compute closed-form metrics from their overrides, the cache
// and the resume, failed evaluations recorded (not thrown), OPT.json's refusals with their
// JSON paths, and the dt/2 override.
//
// the closed-form problem: minimise (x - 1)^2 + (y - 2)^2 subject to x + y <= 2. the
// unconstrained minimum (1, 2) violates the constraint, so the optimum is the projection of
// (1, 2) onto x + y = 2: (0.5, 1.5), objective 0.25 + 0.25 = 0.5.
#include "railquake_config.h"
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/optimize/evaluator.h"
#include "studies/optimize/nlopt_driver.h"
#include "studies/optimize/optimize_run.h"
#include "tests/cli_runner.h"

namespace rq::testing {
namespace {

using optimize::NloptSettings;
using optimize::PointValues;

// the problem on x, y in [-2, 3], u = (x + 2) / 5
PointValues NloptClosedForm(const std::vector<double>& u) {
  const double x = -2 + 5 * u[0], y = -2 + 5 * u[1];
  return {(x - 1) * (x - 1) + (y - 2) * (y - 2), {x + y - 2}};
}

void ExpectClosedFormOptimum(const std::string& algorithm, const std::string& local) {
  NloptSettings s;
  s.algorithm = algorithm;
  s.local = local;
  s.max_evaluations = 2000;
  s.xtol_rel = 1e-8;
  s.constraint_tol = 1e-10;
  const auto r = optimize::RunNlopt({0.5, 0.5}, 1, NloptClosedForm, s);
  ASSERT_GT(r.code, 0) << r.code_name;
  const double x = -2 + 5 * r.u[0], y = -2 + 5 * r.u[1];
  // xtol_rel 1e-8 on u ~ 0.5: the point to ~1e-7; 1e-4 leaves room for AUGLAG's outer
  // iterations, which stop on the same tolerance in the penalised objective
  EXPECT_NEAR(x, 0.5, 1e-4) << algorithm;
  EXPECT_NEAR(y, 1.5, 1e-4) << algorithm;
  EXPECT_NEAR(r.objective, 0.5, 1e-4) << algorithm;
  EXPECT_LE(x + y - 2, 1e-6) << algorithm;
  EXPECT_GT(r.evaluations, 0);
  EXPECT_LE(r.evaluations, s.max_evaluations);
}

TEST(Nlopt, CobylaFindsTheConstrainedOptimum) { ExpectClosedFormOptimum("COBYLA", ""); }
TEST(Nlopt, AuglagWithBobyqaFindsTheConstrainedOptimum) {
  ExpectClosedFormOptimum("AUGLAG", "BOBYQA");
}
TEST(Nlopt, AuglagWithCobylaFindsTheConstrainedOptimum) {
  ExpectClosedFormOptimum("AUGLAG", "COBYLA");
}

TEST(Nlopt, BoundsHoldAndTheBudgetEndsTheRun) {
  // minimum of (x - 5)^2 on [0, 1] (u = x) is at the bound x = 1
  NloptSettings s;
  s.algorithm = "BOBYQA";
  s.max_evaluations = 200;
  int calls = 0;
  const auto r = optimize::RunNlopt(
      {0.2}, 0,
      [&](const std::vector<double>& u) {
        ++calls;
        EXPECT_GE(u[0], 0.0);
        EXPECT_LE(u[0], 1.0);
        return PointValues{(u[0] - 5) * (u[0] - 5), {}};
      },
      s);
  EXPECT_NEAR(r.u[0], 1.0, 1e-6);
  // the outer stop: no point past the third
  s.max_evaluations = 1000;
  calls = 0;
  const auto stopped = optimize::RunNlopt(
      {0.2}, 0,
      [&](const std::vector<double>& u) {
        ++calls;
        return PointValues{(u[0] - 5) * (u[0] - 5), {}};
      },
      s, [&] { return calls >= 3; });
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(stopped.code_name, "NLOPT_FORCED_STOP");
}

TEST(Nlopt, LogScaling) {
  optimize::DesignVariable v;
  v.lower = 1e8;
  v.upper = 1e10;
  v.log = true;
  // the geometric mean is the middle of the log scale
  EXPECT_NEAR(v.ToUnit(1e9), 0.5, 1e-12);
  EXPECT_NEAR(v.FromUnit(0.5), 1e9, 1e9 * 1e-12);
  EXPECT_NEAR(v.FromUnit(0.0), 1e8, 1e-4);
  EXPECT_NEAR(v.FromUnit(1.0), 1e10, 1e-2);
  EXPECT_NEAR(v.FromUnit(v.ToUnit(3.7e9)), 3.7e9, 3.7e9 * 1e-12);
  v.log = false;
  v.lower = 0.05;
  v.upper = 0.25;
  EXPECT_NEAR(v.ToUnit(0.1), 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(v.FromUnit(1.5), 0.25);  // clamped to the bounds
}

// cases that compute the closed-form problem from their overrides: summary
// { "f": (x-1)^2 + (y-2)^2 + shift + 10 dt, "s": x + y, "deviated": x + y > 2.5 }, and a
// failed case (a step failed) when x > fail_above.
class FakeOptimizeExecutor : public batch::CaseExecutor {
 public:
  double fail_above = 1e30;
  int cases_run = 0, calls = 0;
  std::vector<batch::CaseOutcome> Run(const std::vector<batch::CaseSpec>& cases,
                                      const std::filesystem::path& cases_dir,
                                      const std::string& label) override {
    (void)cases_dir;
    (void)label;
    ++calls;
    std::vector<batch::CaseOutcome> out;
    for (const auto& c : cases) {
      nlohmann::json study = ReadJsonFile(c.base_study.string());
      for (const auto& o : c.overrides) study[nlohmann::json::json_pointer(o.pointer)] = o.value;
      const double x = study["x"], y = study["y"], shift = study["shift"],
                   dt = study["integrator"]["dt_s"];
      batch::CaseOutcome o;
      o.name = c.name;
      ++cases_run;
      if (x > fail_above) {
        o.status = "failed";
        o.exit_code = 3;
        o.message = "step failed at t = 0.1 s";
        o.summary = {{"status", "failed"}};
      } else {
        o.status = "ok";
        o.summary = {{"f", (x - 1) * (x - 1) + (y - 2) * (y - 2) + shift + 10 * dt},
                     {"s", x + y},
                     {"deviated", x + y > 2.5},
                     {"derailed_wheels", nlohmann::json::array()},
                     {"status", "ok"}};
      }
      out.push_back(o);
    }
    return out;
  }
  int Workers() const override { return 1; }
};

class Optimize : public ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    Write("base.json", R"({ "study": "fake", "x": 0, "y": 0, "shift": 0,
      "integrator": { "dt_s": 1e-3 }, "output": { "every_s": 1e-2 } })");
  }
  // two load cases (shift 0 and 0.5, mean: +0.25), constraint max over cases of x + y <= 2
  nlohmann::json Opt() {
    return nlohmann::json::parse(R"({
      "base_study": "base.json",
      "variables": [ { "name": "x", "pointer": "/x", "lower": -2, "upper": 3, "start": 0 },
                     { "name": "y", "pointer": "/y", "lower": -2, "upper": 3, "start": 0 } ],
      "load_cases": [ { "name": "a", "set": { "/shift": 0 } },
                      { "name": "b", "set": { "/shift": 0.5 } } ],
      "objective": { "terms": [ { "metric": "/f", "aggregate": "mean" } ] },
      "constraints": [ { "name": "sum", "metric": "/s", "aggregate": "max", "max": 2 } ],
      "algorithm": { "name": "COBYLA", "initial_step": 0.1 },
      "budget": { "max_evaluations": 300, "max_time_s": 60 },
      "tolerances": { "xtol_rel": 1e-7, "constraint_tol": 1e-9 } })");
  }
  optimize::OptSpec Spec(const nlohmann::json& j) {
    const std::string f = Write("opt.json", j.dump());
    return optimize::ReadOptFile(f);
  }
  std::string RefusalOf(const nlohmann::json& j) {
    try {
      Spec(j);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  nlohmann::json Run(const optimize::OptSpec& spec, FakeOptimizeExecutor& ex) {
    optimize::OptimizeOptions o;
    o.quiet = true;
    o.plots = false;
    return optimize::RunOptimize(spec, ex, dir_ / "out", o);
  }
};

TEST_F(Optimize, FindsTheClosedFormOptimumThroughTheEvaluator) {
  const auto spec = Spec(Opt());
  FakeOptimizeExecutor ex;
  const auto r = Run(spec, ex);
  ASSERT_FALSE(r["optimum"].is_null());
  // tolerances as in the direct tests (xtol_rel 1e-7)
  EXPECT_NEAR(r["optimum"]["variables"]["x"].get<double>(), 0.5, 1e-3);
  EXPECT_NEAR(r["optimum"]["variables"]["y"].get<double>(), 1.5, 1e-3);
  // 0.5 + mean(0, 0.5) + 10 dt = 0.5 + 0.25 + 0.01
  EXPECT_NEAR(r["optimum"]["objective"].get<double>(), 0.76, 1e-3);
  EXPECT_TRUE(r["optimum"]["feasible"].get<bool>());
  EXPECT_EQ(r["optimum"]["constraints"][0]["name"], "sum");
  EXPECT_LE(r["optimum"]["constraints"][0]["value"].get<double>(), 2 + 1e-6);
  // two cases per distinct design, plus the two of the dt/2 check
  EXPECT_EQ(ex.cases_run, 2 * r["distinct_designs"].get<int>() + 2);
  EXPECT_GT(r["nlopt"]["return_code"].get<int>(), 0);
  for (const char* f : {"optimum.json", "history.csv", "optimize_report.md"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / f)) << f;
  // history.csv: a header and one row per evaluation
  std::ifstream csv(dir_ / "out" / "history.csv");
  std::string line;
  int rows = -1;
  std::getline(csv, line);
  EXPECT_EQ(line, "evaluation,x,y,objective,sum,feasible,status,wall_s,cached,key");
  for (rows = 0; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, r["evaluations"].get<int>());
}

TEST_F(Optimize, TheDtCheckHalvesTheStep) {
  const auto spec = Spec(Opt());
  FakeOptimizeExecutor ex;
  const auto r = Run(spec, ex);
  const auto& d = r["dt_check"];
  EXPECT_DOUBLE_EQ(d["dt2_s"].get<double>(), 5e-4);
  // the fake's objective carries 10 dt: halving dt lowers it by exactly 10 * 5e-4
  EXPECT_NEAR(d["objective_dt2"].get<double>() - d["objective_dt"].get<double>(), -5e-3, 1e-12);
  EXPECT_TRUE(d["same_outcome"].get<bool>());
  EXPECT_TRUE(d["holds"].get<bool>());  // 0.005 / 0.76 < 0.1
  // a tolerance below the change: it does not hold
  auto j = Opt();
  j["dt_check"] = {{"objective_rtol", 0.005}};
  FakeOptimizeExecutor ex2;
  std::filesystem::remove_all(dir_ / "out");
  EXPECT_FALSE(Run(Spec(j), ex2)["dt_check"]["holds"].get<bool>());
}

TEST_F(Optimize, HalvedStepOverridesKeepWholeOutputSteps) {
  std::string note;
  auto o = optimize::HalvedStepOverrides(
      {{"integrator", {{"dt_s", 1e-4}}}, {"output", {{"every_s", 0.002}, {"vtk_every_s", 0.05}}}},
      &note);
  ASSERT_EQ(o.size(), 1u);  // 40 and 1000 steps of 5e-5 s: nothing to adjust
  EXPECT_EQ(o[0].pointer, "/integrator/dt_s");
  EXPECT_DOUBLE_EQ(o[0].value.get<double>(), 5e-5);
  EXPECT_TRUE(note.empty());
  // 1.2e-4 s is 2.4 steps of 5e-5 s: moved to 2 steps, said in the note
  o = optimize::HalvedStepOverrides(
      {{"integrator", {{"dt_s", 1e-4}}}, {"output", {{"every_s", 1.2e-4}}}}, &note);
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[1].pointer, "/output/every_s");
  EXPECT_NEAR(o[1].value.get<double>(), 1e-4, 1e-18);
  EXPECT_NE(note.find("/output/every_s"), std::string::npos);
}

TEST_F(Optimize, ResumeReplaysTheCacheAndRunsNothing) {
  const auto spec = Spec(Opt());
  FakeOptimizeExecutor first;
  const auto r1 = Run(spec, first);
  // the same command again (a new process: a new executor and evaluator)
  FakeOptimizeExecutor second;
  const auto r2 = Run(spec, second);
  EXPECT_EQ(second.calls, 1);  // only the dt/2 check, which is not an evaluation
  EXPECT_EQ(r2["evaluations"], r1["evaluations"]);
  EXPECT_EQ(r2["optimum"]["variables"], r1["optimum"]["variables"]);
  EXPECT_EQ(r2["optimum"]["key"], r1["optimum"]["key"]);
  std::ifstream csv(dir_ / "out" / "history.csv");
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) EXPECT_NE(line.find(",1,"), std::string::npos) << line;
}

TEST_F(Optimize, IdenticalDesignsAreEvaluatedOnce) {
  const auto spec = Spec(Opt());
  FakeOptimizeExecutor ex;
  optimize::Evaluator ev(spec, ex, dir_ / "out", nullptr);
  const auto& a = ev.Evaluate({0.25, 0.5});
  EXPECT_FALSE(a.cached);
  const std::string key = a.key;
  const auto& b = ev.Evaluate({0.25, 0.5});
  EXPECT_TRUE(b.cached);
  EXPECT_EQ(b.key, key);
  EXPECT_EQ(ex.cases_run, 2);
  EXPECT_EQ(ev.History().size(), 2u);
  // closed form: mean over shifts 0, 0.5 of 0.5625 + 2.25 + shift + 0.01
  EXPECT_NEAR(b.objective, 0.5625 + 2.25 + 0.25 + 0.01, 1e-12);
  EXPECT_NE(ev.Evaluate({0.25, 0.5000001}).key, key);
}

TEST_F(Optimize, AFailedEvaluationIsARecordedInfeasiblePoint) {
  const auto spec = Spec(Opt());
  FakeOptimizeExecutor ex;
  ex.fail_above = 0.4;
  optimize::Evaluator ev(spec, ex, dir_ / "out", nullptr);
  const auto ok = ev.Point({0.4, 0.5});  // x = 0
  const auto& good = ev.History().back();
  EXPECT_TRUE(good.feasible);
  const auto bad = ev.Point({0.6, 0.5});  // x = 1 > 0.4: its cases fail
  const auto& e = ev.History().back();
  EXPECT_EQ(e.status, "failed");
  EXPECT_FALSE(e.feasible);
  EXPECT_TRUE(std::isnan(e.objective));
  EXPECT_NE(e.message.find("step failed"), std::string::npos);
  // NLopt sees a worse objective than any seen and a violated constraint
  EXPECT_GT(bad.objective, ok.objective);
  EXPECT_GT(bad.constraints[0], 0.0);
  // a whole optimisation with failing designs still ends with a feasible optimum at x <= 0.4
  FakeOptimizeExecutor ex2;
  ex2.fail_above = 0.4;
  const auto r = Run(spec, ex2);
  ASSERT_FALSE(r["optimum"].is_null());
  EXPECT_LE(r["optimum"]["variables"]["x"].get<double>(), 0.4);
  EXPECT_GT(r["failed_evaluations"].get<int>(), 0);
}

TEST_F(Optimize, RefusesBadOptFilesNamingTheJsonPath) {
  auto with = [&](auto edit) {
    auto j = Opt();
    edit(j);
    return RefusalOf(j);
  };
  EXPECT_NE(with([](auto& j) { j["variables"][1]["pointer"] = "/z"; })
                .find("opt.json: /variables/1/pointer: expected a JSON pointer to a number in the "
                      "base study"),
            std::string::npos);
  EXPECT_NE(
      with([](auto& j) { j["budget"]["max_evals"] = 3; }).find("/budget/max_evals: unknown key"),
      std::string::npos);
  EXPECT_NE(with([](auto& j) { j["variables"][0]["start"] = 7; }).find("/variables/0/start"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["variables"][0]["scale"] = "log";
            }).find("/variables/0/lower: expected a number > 0"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["algorithm"]["name"] = "BOBYQA";
            }).find("/algorithm/name: \"BOBYQA\" cannot take nonlinear constraints"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["algorithm"]["name"] = "SLSQP";
            }).find("/algorithm/name: expected one of"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["objective"]["terms"][0]["aggregate"] = "median";
            }).find("/objective/terms/0/aggregate"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["constraints"][0]["variable"] = "w";
            }).find("/constraints/0: expected exactly one of"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["load_cases"][0]["set"]["/x"] = 1;
            }).find("/load_cases/0/set/~1x: the design variable \"x\" sets this pointer"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) {
              j["load_cases"][1]["set"]["/integrator/dt_s"] = 1e-4;
            }).find("/load_cases/1/set: \"/integrator/dt_s\""),
            std::string::npos);
  // a record file that is not there (a preset naming ../shared in a clone without it)
  const std::string missing = with([](auto& j) {
    j["load_cases"][0]["set"]["/ground_motion"] = {
        {"direction", "y"}, {"record", {{"file", "../nowhere/kobe.txt"}, {"format", "text"}}}};
  });
  EXPECT_NE(
      missing.find("/load_cases/0/set/~1ground_motion/record/file: expected an existing file"),
      std::string::npos)
      << missing;
  EXPECT_NE(missing.find("nowhere/kobe.txt"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["base_study"] = "none.json"; }).find("/base_study"),
            std::string::npos);
}

TEST_F(Optimize, AMetricMissingFromTheSummaryIsRefused) {
  auto j = Opt();
  j["objective"]["terms"][0]["metric"] = "/max_guard_force_kN/value";
  FakeOptimizeExecutor ex;
  try {
    Run(Spec(j), ex);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("/objective/terms/0/metric: \"/max_guard_force_kN/value\""),
        std::string::npos)
        << e.what();
  }
}

TEST_F(Optimize, ThePresetsParse) {
  const std::string dir = std::string(RAILQUAKE_SOURCE_DIR) + "/data/studies/";
  const auto spec = optimize::ReadOptFile(dir + "guard_design.json");
  ASSERT_EQ(spec.variables.size(), 3u);
  EXPECT_TRUE(spec.variables[2].log);
  EXPECT_EQ(spec.load_cases.size(), 2u);
  // the records preset names ../shared beside the repository: copied where there is none, it
  // is refused with the record's path
  std::filesystem::create_directories(dir_ / "a" / "b" / "c");
  for (const char* f : {"guard_design_records.json", "guard_design_base.json"})
    std::filesystem::copy_file(dir + f, dir_ / "a" / "b" / "c" / f);
  try {
    optimize::ReadOptFile((dir_ / "a" / "b" / "c" / "guard_design_records.json").string());
    FAIL() << "accepted without ../shared";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/load_cases/1/set/~1ground_motion/record/file"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("shared/data/records/IELC180.AT2"), std::string::npos);
  }
}

TEST_F(Optimize, TheCliRefusesAMissingFileWithExit2) {
  const CliResult r = RunCli({"optimize", (dir_ / "none.json").string(), "--out", (dir_ / "o").string(), "--quiet"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("none.json"), std::string::npos);
}

}  // namespace
}  // namespace rq::testing
