// issue 13 §6: checks cannot pass vacuously. a check whose quantity did not occur (or is
// not a number) is "not exercised" and fails its report; a report whose sections make
// another number of checks than they expect fails; the measured figures are diffed against
// a baseline with stated tolerances, and a figure beyond its tolerance or missing fails.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/verify.h"
#include "tests/cli_runner.h"
#include "verification/baseline.h"
#include "verification/check.h"
#include "verification/structure_report.h"

namespace fs = std::filesystem;

namespace {

using rq::testing::RunCli;
using rq::verification::Check;
using rq::verification::Checks;
using rq::verification::Figures;

// 1 + 1e-12 against 1: a pass by any limit above 1e-12
Check Good(const std::string& name) { return {"test", name, "1", 1.0 + 1e-12, 1.0, 1e-9, false, "m"}; }

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// a baseline of one figure, value v, tolerance `tol` ("relative" or "absolute")
std::string OneFigureBaseline(const std::string& name, double v, const std::string& kind, double tol) {
  nlohmann::json j = {{"report", "test"}, {"mode", "full"}, {"about", "a test baseline"},
                      {"figures", {{{"name", name}, {"value", v}, {"unit", "m"},
                                    {"tolerance", {{kind, tol}}}, {"reason", "test"},
                                    {"source", "test"}}}}};
  return j.dump(2);
}

class VerifyReportTest : public rq::testing::ScratchDirTest {};

TEST(Check, NotExercisedOrNotANumberFails) {
  Check c = Good("x");
  EXPECT_TRUE(c.Passed());
  c.exercised = false;  // the quantity did not occur: 0 against 0 is not a pass
  EXPECT_FALSE(c.Exercised());
  EXPECT_FALSE(c.Passed());
  Check n = Good("nan");
  n.computed = std::nan("");
  EXPECT_FALSE(n.Exercised());
  EXPECT_FALSE(n.Passed());
  Check e = Good("nan expected");
  e.expected = std::nan("");
  EXPECT_FALSE(e.Exercised());
  // 0 against 0 with an absolute limit passes only while exercised
  Check z{"test", "zero", "0", 0.0, 0.0, 1e-4, true, "m"};
  EXPECT_TRUE(z.Passed());
  z.exercised = false;
  EXPECT_FALSE(z.Passed());
}

TEST(Baseline, WithinToleranceBeyondAndMissing) {
  const fs::path dir = fs::temp_directory_path() / ("rq_baseline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& text) {
    const fs::path p = dir / "b.json";
    std::ofstream(p) << text;
    return p.string();
  };
  const Figures now = {{"a", 1.0 + 1e-10, "m"}, {"zero", 2e-16, "m"}, {"nan", std::nan(""), "m"}};
  // 1e-10 relative off: within 1e-9, beyond 1e-11
  EXPECT_EQ(rq::verification::DiffBaseline(now, write(OneFigureBaseline("a", 1.0, "relative", 1e-9))).Failed(), 0);
  EXPECT_EQ(rq::verification::DiffBaseline(now, write(OneFigureBaseline("a", 1.0, "relative", 1e-11))).Failed(), 1);
  // absolute: 2e-16 against 0 within 1e-15, beyond 1e-16
  EXPECT_EQ(rq::verification::DiffBaseline(now, write(OneFigureBaseline("zero", 0.0, "absolute", 1e-15))).Failed(), 0);
  EXPECT_EQ(rq::verification::DiffBaseline(now, write(OneFigureBaseline("zero", 0.0, "absolute", 1e-16))).Failed(), 1);
  // a figure the run did not measure, or measured as NaN, fails
  const auto missing = rq::verification::DiffBaseline(now, write(OneFigureBaseline("b", 1.0, "relative", 1.0)));
  EXPECT_EQ(missing.Failed(), 1);
  EXPECT_NE(missing.Markdown().find("MISSING"), std::string::npos);
  EXPECT_EQ(rq::verification::DiffBaseline(now, write(OneFigureBaseline("nan", 1.0, "relative", 1.0))).Failed(), 1);
  // no baseline file: one failure, not an error
  EXPECT_EQ(rq::verification::DiffBaseline(now, (dir / "none.json").string()).Failed(), 1);
  // a relative tolerance on 0 is refused, naming the path
  try {
    rq::verification::DiffBaseline(now, write(OneFigureBaseline("zero", 0.0, "relative", 1e-9)));
    ADD_FAILURE() << "a relative tolerance on 0 was accepted";
  } catch (const rq::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/figures/0/value"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// RunChecksReport on two small sections: the count, the not-exercised check and the
// baseline each fail the report on their own
TEST_F(VerifyReportTest, CountNotExercisedAndBaselineEachFail) {
  const std::string figure = "test: one";  // a check's computed value is a figure
  rq::ReportBaseline b;
  b.file = Write("b.json", OneFigureBaseline(figure, 1.0, "relative", 1e-9));
  const auto run = [&](const rq::CheckSources& sources, const std::string& name) {
    return rq::RunChecksReport("test", "test", "report.md", sources, (dir_ / name).string(), true, {}, b);
  };
  const rq::CheckSources good = {{"one", [] { return Checks{Good("one")}; }, 1}};
  EXPECT_EQ(run(good, "good"), 0);
  EXPECT_NE(Slurp(dir_ / "good" / "report.md").find("checks: 1 of 1"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "good" / "figures.json"));

  // a section expecting 2 checks that makes 1 (one dropped out): fails
  const rq::CheckSources short_count = {{"one", [] { return Checks{Good("one")}; }, 2}};
  EXPECT_EQ(run(short_count, "count"), 1);
  EXPECT_NE(Slurp(dir_ / "count" / "report.md").find("checks: 1 of 2"), std::string::npos);

  // a check whose quantity did not occur: not exercised, fails, and its figure is missing
  const rq::CheckSources idle = {{"one", [] {
                                    Check c = Good("one");
                                    c.exercised = false;
                                    return Checks{c};
                                  }, 1}};
  EXPECT_EQ(run(idle, "idle"), 2);  // the check and its baseline figure
  EXPECT_NE(Slurp(dir_ / "idle" / "report.md").find("not exercised"), std::string::npos);

  // the baseline tampered: the figure 1e-6 away with a tolerance of 1e-9
  b.file = Write("tampered.json", OneFigureBaseline(figure, 1.0 + 1e-6, "relative", 1e-9));
  EXPECT_EQ(run(good, "tampered"), 1);
  EXPECT_NE(Slurp(dir_ / "tampered" / "report.md").find("DIFFERS"), std::string::npos);
}

// the seed scenario with no shaking (amplitude 0, the quick entry window): nothing lifts,
// moves sideways or is amplified, so the window checks have no quantity: they are not
// exercised and `verify scenario` fails (exit 4) instead of passing 0 against 0. the
// structure keeps its modes up to 5 Hz (3 of them, not 97 up to 30 Hz): nothing excites
// it either way, and Newmark's Newton matrix is then small (the test took 109 s of the
// sanitizer run with all 97)
TEST_F(VerifyReportTest, ScenarioWithoutShakingIsNotExercised) {
  nlohmann::json s;
  std::ifstream(std::string(RAILQUAKE_SOURCE_DIR) + "/data/studies/paper_scenario.json") >> s;
  s["ground_motion"]["sine"]["amplitude_m_s2"] = 0.0;
  s["structure"]["reduction"]["fmax_hz"] = 5.0;
  // its files are relative to the scenario's folder: the copy names them absolutely
  const fs::path src = fs::path(RAILQUAKE_SOURCE_DIR) / "data" / "studies";
  s["train"] = (src / s["train"].get<std::string>()).string();
  s["structure"]["viaduct"] = (src / s["structure"]["viaduct"].get<std::string>()).string();
  const std::string study = Write("still.json", s.dump(2));
  const fs::path out = dir_ / "still";
  const rq::testing::CliResult r =
      RunCli({"verify", "scenario", "--quick", "--quiet", "--study", study, "--out", out.string()});
  EXPECT_EQ(r.status, 4) << r.output;
  const std::string md = Slurp(out / "scenario_report.md");
  EXPECT_NE(md.find("FAIL (not exercised)"), std::string::npos) << md;
  EXPECT_NE(md.find("checks: 4 of 4"), std::string::npos) << md;
}

// the cheapest report with a baseline, `verify roundoff --quick`, against a copy of its
// committed baseline with one figure moved by 100 times its tolerance: that figure differs,
// the report fails (exit 4); every other figure is within its tolerance. (against the
// committed baseline itself the report passes: test_cli's VerifyRoundoffQuickWritesTheReport)
TEST_F(VerifyReportTest, RoundoffQuickAgainstATamperedBaseline) {
  nlohmann::json b;
  std::ifstream(std::string(RAILQUAKE_SOURCE_DIR) + "/verification/expected/roundoff_quick.json") >> b;
  ASSERT_GT(b["figures"].size(), 1u);
  nlohmann::json& f = b["figures"][0];
  const double v = f["value"].get<double>();
  f["value"] = f["tolerance"].contains("relative")
                   ? v * (1.0 + 100.0 * f["tolerance"]["relative"].get<double>())
                   : v + 100.0 * f["tolerance"]["absolute"].get<double>();
  const std::string tampered = Write("tampered.json", b.dump(2));
  const fs::path out = dir_ / "ro";
  const rq::testing::CliResult r =
      RunCli({"verify", "roundoff", "--quick", "--quiet", "--baseline", tampered, "--out", out.string()});
  EXPECT_EQ(r.status, 4) << r.output;
  const std::string md = Slurp(out / "roundoff.md");
  EXPECT_NE(md.find("DIFFERS"), std::string::npos);
  const std::string within = "baseline figures: " + std::to_string(b["figures"].size() - 1) + " of " +
                             std::to_string(b["figures"].size()) + " within tolerance";
  EXPECT_NE(md.find(within), std::string::npos) << md;
}

}  // namespace
