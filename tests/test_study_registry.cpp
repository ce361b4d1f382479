// the study registry (studies/study_registry.h) and the recorder (studies/output/recorder.h): the
// kinds it lists, the refusal of an unknown kind, every kind's named metrics found in the
// summary of a real (short) run of it, parse before work (a file the study names that is
// missing is refused before any modal analysis, and nothing is written), and the recorder's
// CSV and peaks against values worked by hand.
#include "railquake_config.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/output/output_dir.h"
#include "studies/output/recorder.h"
#include "studies/study_registry.h"
#include "tests/cli_runner.h"

namespace rq::testing {
namespace {

namespace fs = std::filesystem;
const std::string kRegistrySource = RAILQUAKE_SOURCE_DIR;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StudyRegistry, ListsTheKindsInOrder) {
  std::vector<std::string> names;
  for (const StudyKind* k : StudyKinds()) names.push_back(k->Name());
  // the four of issue 12 first, then the boundary study; kinds added later follow them
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 5),
            (std::vector<std::string>{"sdof", "structure", "train", "scenario", "boundary"}));
  std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size()) << "a kind registered twice";
  for (const StudyKind* k : StudyKinds()) {
    EXPECT_EQ(FindStudyKind(k->Name()), k);
    EXPECT_FALSE(k->Description().empty()) << k->Name();
    std::set<std::string> metric_names;
    for (const MetricInfo& m : k->Metrics()) {
      EXPECT_TRUE(metric_names.insert(m.name).second) << k->Name() << ": " << m.name << " twice";
      EXPECT_EQ(m.pointer.substr(0, 1), "/") << k->Name() << ": " << m.name;
      EXPECT_FALSE(m.description.empty()) << k->Name() << ": " << m.name;
    }
    EXPECT_FALSE(metric_names.empty()) << k->Name();
  }
  EXPECT_EQ(FindStudyKind("structures"), nullptr);
  EXPECT_EQ(FindStudyKind(""), nullptr);
}

TEST(StudyRegistry, AnUnknownKindNamesTheFileThePathAndTheKnownKinds) {
  const auto message = [](const nlohmann::json& root) {
    try {
      StudyKindOf(root, "f.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string known = "\"sdof\", \"structure\", \"train\", \"scenario\"";
  const std::string bogus = message({{"study", "bogus"}});
  EXPECT_EQ(bogus.rfind("f.json: /study: expected one of " + known, 0), 0u) << bogus;
  EXPECT_NE(bogus.find("got \"bogus\""), std::string::npos) << bogus;
  EXPECT_NE(message({{"t_end_s", 1}}).find("/study: expected one of " + known), std::string::npos);
  EXPECT_NE(message({{"t_end_s", 1}}).find("got nothing (missing)"), std::string::npos);
  EXPECT_NE(message({{"study", 3}}).find("got 3"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("f.json: /: expected an object"), std::string::npos);
  EXPECT_EQ(&StudyKindOf({{"study", "train"}}, "f.json"), FindStudyKind("train"));
}

class StudyRegistryCli : public ScratchDirTest {};

TEST_F(StudyRegistryCli, AnUnknownKindExitsWith2AndWritesNothing) {
  const std::string f = Write("bad.json", R"({ "study": "boundry", "t_end_s": 1 })");
  const CliResult r = RunCli({"run", f, "--out", (dir_ / "out").string(), "--quiet"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json: /study: expected one of \"sdof\", \"structure\", \"train\", "
                          "\"scenario\""),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("got \"boundry\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // the listing names every kind
  const CliResult l = RunCli({"studies", "--metrics"});
  EXPECT_EQ(l.status, 0) << l.output;
  for (const StudyKind* k : StudyKinds()) {
    EXPECT_NE(l.output.find("  " + k->Name() + ": "), std::string::npos) << l.output;
    for (const MetricInfo& m : k->Metrics())
      EXPECT_NE(l.output.find(m.pointer), std::string::npos) << m.pointer;
  }
}

// --- every kind's metrics in a real run -------------------------------------------------

// short studies of each kind (a few hundred steps; the scenario on a 2-span viaduct)
struct CheapStudy {
  std::string kind;
  nlohmann::json root;
};

std::vector<CheapStudy> CheapStudies(const fs::path& dir) {
  std::vector<CheapStudy> out;
  out.push_back({"sdof", nlohmann::json::parse(R"({ "study": "sdof",
    "system": { "omega_rad_s": 0.6283185307179586, "damping_ratio": 0.1, "gravity_N": 9.8,
                "contact": { "stiffness_N_per_m": 5000, "gap_m": 0.03 } },
    "integrator": { "method": "exact", "dt_s": 1e-3 }, "t_end_s": 2.0,
    "output": { "every_s": 0.01 } })")});
  out.push_back({"structure", nlohmann::json::parse(R"({ "study": "structure",
    "model": ")" + kRegistrySource + R"(/data/structures/column.json",
    "reduction": { "modes": 2 }, "damping": { "modal": { "zeta": 0.05 } },
    "ground_motion": { "direction": "y",
                       "sine": { "amplitude_m_s2": 5.4, "frequency_hz": 1.0, "waves": 1 } },
    "integrator": { "method": "exact", "dt_s": 1e-3 }, "t_end_s": 0.5,
    "output": { "every_s": 0.01 },
    "record": [ { "node": 10, "dof": "uy" }, { "node": 5, "dof": "uy" } ] })")});
  const std::string wheel_rail = R"(
    "wheel_rail": { "profiles": "shinkansen" },
    "track": { "surface_below_rail_top_m": 0.19, "stiffness_N_per_m": 1e8 },
    "guards": [ { "side": "field", "distance_from_rail_m": 0.25, "width_m": 0.1,
                  "height_m": 0.1, "stiffness_N_per_m2": 2e9 } ],
    "ground_motion": { "direction": "y",
                       "sine": { "amplitude_m_s2": 5.4, "frequency_hz": 1, "waves": 1 } },
    "integrator": { "method": "exact", "dt_s": 1e-4, "force_rtol": 1e-8 },)";
  out.push_back({"train", nlohmann::json::parse(R"({ "study": "train",
    "train": ")" + kRegistrySource + R"(/data/trains/shinkansen_car.json", "speed_km_h": 200,)" +
                                                 wheel_rail + R"(
    "t_end_s": 0.02, "output": { "every_s": 0.002 } })")});
  // the seed's viaduct cut to 2 spans (16 m): its modes in well under a second
  nlohmann::json viaduct = ReadJsonFile(kRegistrySource + "/data/structures/paper_viaduct.json");
  viaduct["viaduct"]["spans"] = 2;
  std::ofstream(dir / "viaduct2.json") << viaduct.dump(1);
  out.push_back({"scenario", nlohmann::json::parse(R"({ "study": "scenario",
    "train": ")" + kRegistrySource + R"(/data/trains/shinkansen_car.json", "speed_km_h": 200,
    "start": { "front_x_m": 14.0 },
    "structure": { "viaduct": "viaduct2.json", "reduction": { "modes": 10 } },)" +
                                                    wheel_rail + R"(
    "t_end_s": 0.01, "output": { "every_s": 0.002, "vtk_every_s": 0.01 } })")});
  return out;
}

TEST_F(StudyRegistryCli, EveryKindsMetricsAreInTheSummaryOfARealRun) {
  for (const CheapStudy& c : CheapStudies(dir_)) {
    SCOPED_TRACE(c.kind);
    const std::string source = (dir_ / (c.kind + ".json")).string();
    std::ofstream(source) << c.root.dump(1);
    const StudyKind& kind = StudyKindOf(c.root, source);
    ASSERT_EQ(kind.Name(), c.kind);
    const fs::path out = dir_ / ("out_" + c.kind);
    nlohmann::json summary;
    {
      OutputStage stage(out);
      summary = kind.Parse(c.root, source)->Run(stage, true);
      stage.Commit();
    }
    EXPECT_EQ(summary["status"], "ok");
    // the summary returned is the one written
    EXPECT_EQ(ReadJsonFile((out / "summary.json").string()), summary);
    for (const MetricInfo& m : kind.Metrics()) {
      const nlohmann::json::json_pointer p(m.pointer);
      ASSERT_TRUE(summary.contains(p)) << m.name << " " << m.pointer;
      // a metric is one value (a column of a results table), not an object or a list
      EXPECT_TRUE(summary[p].is_primitive()) << m.name << " " << summary[p].dump();
    }
    // the counts added for the metrics are the lengths of the lists they count
    if (summary.contains("derailed_wheels")) {
      EXPECT_EQ(summary["derailed_wheels_count"].get<size_t>(), summary["derailed_wheels"].size());
      EXPECT_EQ(summary["guard_impacts_count"].get<size_t>(), summary["guard_impacts"].size());
    }
  }
}

// the peaks the recorder kept are the extremes of the history it wrote (history.csv at 17
// digits round-trips every double, so the comparison is exact); the structure's peak over
// all channels is the largest channel peak, at a row of history.csv that holds it.
TEST_F(StudyRegistryCli, PeaksAreTheExtremesOfTheHistoryWritten) {
  const std::vector<CheapStudy> studies = CheapStudies(dir_);
  for (const CheapStudy& c : {studies[0], studies[1]}) {
    const std::string source = (dir_ / (c.kind + ".json")).string();
    OutputStage stage(dir_ / ("out_" + c.kind));
    const nlohmann::json s = StudyKindOf(c.root, source).Parse(c.root, source)->Run(stage, true);
    std::ifstream h(stage.File("history.csv"));
    std::string line;
    std::getline(h, line);
    std::vector<std::string> header;
    {
      std::stringstream ss(line);
      for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
    }
    std::vector<std::vector<double>> rows;
    while (std::getline(h, line)) {
      std::vector<double> r;
      std::stringstream ss(line);
      for (std::string f; std::getline(ss, f, ',');) r.push_back(std::stod(f));
      ASSERT_EQ(r.size(), header.size());
      rows.push_back(r);
    }
    ASSERT_EQ(static_cast<int64_t>(rows.size()), s["samples"].get<int64_t>());
    const auto column = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      EXPECT_NE(it, header.end()) << name;
      std::vector<double> v;
      for (const auto& r : rows) v.push_back(r[it - header.begin()]);
      return v;
    };
    const auto max_abs = [](const std::vector<double>& v) {
      double m = 0.0;
      for (double x : v) m = std::max(m, std::abs(x));
      return m;
    };
    if (c.kind == "sdof") {
      const std::vector<double> x = column("x");
      const nlohmann::json& p = s["peaks_over_samples"];
      EXPECT_EQ(p["max_x_m"].get<double>(), *std::max_element(x.begin(), x.end()));
      EXPECT_EQ(p["min_x_m"].get<double>(), *std::min_element(x.begin(), x.end()));
      EXPECT_EQ(p["max_abs_v_m_s"].get<double>(), max_abs(column("v")));
      EXPECT_EQ(p["max_abs_a_m_s2"].get<double>(), max_abs(column("a")));
      // the gap spring's force K max(x - G, 0) at the largest x
      EXPECT_EQ(p["max_contact_force_N"].get<double>(),
                5000.0 * std::max(0.0, p["max_x_m"].get<double>() - 0.03));
    } else {
      // 9 digits in this file: the peaks agree to 5e-9 relative (half a unit in the 9th)
      double top = 0.0;
      std::string top_channel;
      for (const nlohmann::json& ch : s["channels"]) {
        std::string base = ch["channel"].get<std::string>();
        std::replace(base.begin(), base.end(), ' ', '_');
        const double d = ch["peak_abs_displacement_m"].get<double>();
        EXPECT_NEAR(d, max_abs(column(base + "_d")), 5e-9 * d);
        if (d > top) {
          top = d;
          top_channel = ch["channel"];
        }
      }
      const nlohmann::json& all = s["peak_abs_displacement_m"];
      EXPECT_EQ(all["value"].get<double>(), top);
      EXPECT_EQ(all["channel"], top_channel);
      // at its time, history.csv's row holds it
      std::string base = top_channel;
      std::replace(base.begin(), base.end(), ' ', '_');
      const std::vector<double> t = column("t_s"), d = column(base + "_d");
      bool found = false;
      for (size_t k = 0; k < t.size(); ++k)
        if (std::abs(t[k] - all["t_s"].get<double>()) < 1e-12) {
          found = true;
          EXPECT_NEAR(std::abs(d[k]), top, 5e-9 * top);
        }
      EXPECT_TRUE(found) << "no row at t = " << all["t_s"];
      EXPECT_NEAR(s["ground_motion"]["peak_m_s2"].get<double>(), max_abs(column("ug_acc_m_s2")),
                  5e-9 * 5.4);
    }
  }
}

// --- parse before work ------------------------------------------------------------------

// the seed's scenario (data/studies/paper_scenario.json) with its ground motion from a record
// file that is not there: the code before the registry read the record only after the
// viaduct's modal analysis and static state (1.5-4 s of `railquake run` in Release on a
// shared machine); Parse refuses it before (0.02-0.06 s measured in Release). Speed is not
// asserted in tests: that the modal analysis was not reached is checked by its progress line
// ("modes ..."), which the command line below must never print.
TEST_F(StudyRegistryCli, AMissingRecordIsRefusedBeforeAnyModalAnalysis) {
  const std::string source = kRegistrySource + "/data/studies/paper_scenario.json";
  nlohmann::json root = ReadJsonFile(source);
  const StudyKind& kind = StudyKindOf(root, source);
  root["ground_motion"] = {{"direction", "y"},
                           {"record", {{"file", "no_such_record.at2"}, {"format", "at2"}}}};
  std::string message;
  try {
    kind.Parse(root, source);
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("paper_scenario.json: /ground_motion/record/file"), std::string::npos)
      << message;
  EXPECT_NE(message.find("no_such_record.at2"), std::string::npos) << message;

  // through the command line, without --quiet: exit 2, nothing written, and the scenario's
  // progress line of its modal analysis ("modes ...") never printed
  // (from the scratch folder its relative paths would not resolve: made absolute)
  root["train"] = kRegistrySource + "/data/trains/shinkansen_car.json";
  root["structure"]["viaduct"] = kRegistrySource + "/data/structures/paper_viaduct.json";
  const std::string f = Write("scenario.json", root.dump(1));
  const CliResult r = RunCli({"run", f, "--out", (dir_ / "out").string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("scenario.json: /ground_motion/record/file"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("modes"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// every kind that names files refuses a missing or wrong one with the path that names it,
// before it builds anything (exit 2, no output folder, no progress line)
TEST_F(StudyRegistryCli, EveryNamedFileAndGroupIsCheckedInParse) {
  const std::vector<CheapStudy> studies = CheapStudies(dir_);
  struct Case {
    size_t study;
    std::string pointer;
    nlohmann::json value;
    std::string message;
  };
  const std::vector<Case> cases = {
      {1, "/model", "missing_model.json", "/model: "},
      {1, "/record/1/node", 99, "/record/1/node: expected a node of"},
      {1, "/record/1", {{"group", "piers"}, {"dof", "uy"}}, "/record/1/group: no node group \"piers\""},
      {2, "/train", "missing_train.json", "/train: "},
      {2, "/ground_motion", {{"direction", "y"}, {"record", {{"file", "gone.at2"}, {"format", "at2"}}}},
       "/ground_motion/record/file: "},
      {2, "/kick", {{"wheelset", 5}, {"lateral_velocity_m_s", 0.1}}, "/kick/wheelset: expected 1..4"},
      {3, "/ground_motion",
       {{"components",
         {{{"direction", "y"}, {"sine", {{"amplitude_m_s2", 1}, {"frequency_hz", 1}, {"waves", 1}}}},
          {{"direction", "z"}, {"record", {{"file", "gone.txt"}, {"format", "text"},
                                           {"dt_s", 0.01}, {"units", "g"}}}}}}},
       "/ground_motion/components/1/record/file: "},
      {3, "/structure/viaduct", "missing_viaduct.json", "/structure/viaduct: "},
      {3, "/structure/track", 3, "/structure/track: expected 1..2"},
      {3, "/record", {{{"group", "pier_7_top"}, {"dof", "uy"}}}, "/record/0/group: no node group"},
      {3, "/structure/middle_pier_top", "pier_top", "/structure/middle_pier_top: no node group"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer + " = " + c.value.dump());
    nlohmann::json root = studies[c.study].root;
    root[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string f = Write("bad.json", root.dump(1));
    const CliResult r = RunCli({"run", f, "--out", (dir_ / "bad_out").string()});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("bad.json: " + c.message), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("modes"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad_out"));
  }
}

// --- the recorder ----------------------------------------------------------------------

TEST_F(StudyRegistryCli, RecorderWritesTheHistoryEventsAndSummaryAsDeclared) {
  {
    OutputStage stage(dir_ / "rec");
    Recorder rec(stage);
    HistoryChannels& h = rec.history();
    EXPECT_EQ(h.AddColumn("t_s", 17), 0);
    EXPECT_EQ(h.AddColumn("x_m"), 1);  // 9 digits by default
    EXPECT_EQ(h.AddColumn("code", 0), 2);
    EXPECT_EQ(h.Header(), "t_s,x_m,code");
    rec.OpenHistory();
    EXPECT_THROW(h.AddColumn("late"), InternalError);
    h.Value(0.1);
    h.Value(1.0 / 3.0);
    h.Value(2.6);
    h.EndRow();
    h.Value(0.2);
    h.Value(-2e-7);
    h.Value(-1.0);
    h.EndRow();
    h.Value(0.3);
    EXPECT_THROW(h.EndRow(), InternalError);  // a row short of its columns
    h.Value(5.0);
    h.Value(1.0);
    EXPECT_THROW(h.Value(7.0), InternalError);  // a value past the last column
    h.EndRow();
    EXPECT_EQ(h.rows(), 3);
    h.Close();
    rec.AddEvent({0.25, "car1.ws1.left", "lift", 0.0});
    rec.AddEvent({1.0 / 3.0, "car1.ws1.left", "guard_peak", 123456.789});
    rec.WriteEvents();
    rec.WriteSummary({{"a", 1}});
    stage.Commit();
  }
  // 0.1 to 17 digits is 0.10000000000000001 (the double nearest 0.1); 1/3 to 9 digits is
  // 0.333333333; 2.6 as a whole number rounds to 3
  EXPECT_EQ(ReadText(dir_ / "rec" / "history.csv"),
            "t_s,x_m,code\n"
            "0.10000000000000001,0.333333333,3\n"
            "0.20000000000000001,-2e-07,-1\n"
            "0.29999999999999999,5,1\n");
  EXPECT_EQ(ReadText(dir_ / "rec" / "events.csv"),
            "t_s,wheel,event,value\n"
            "0.25,car1.ws1.left,lift,0\n"
            "0.333333333,car1.ws1.left,guard_peak,123456.789\n");
  EXPECT_EQ(ReadText(dir_ / "rec" / "summary.json"), "{\n  \"a\": 1\n}\n");
}

TEST(Recorder, PeaksKeepTheExtremeItsFirstTimeAndWhere) {
  // x(t) at t = 0, 1, 2, 3, 4: 1, -3, 2, 3, -0.5 (at wheels 0, 1, 2, 3, 4)
  const double t[] = {0, 1, 2, 3, 4}, x[] = {1, -3, 2, 3, -0.5};
  Peak abs_peak, max_peak(Peak::Kind::kMax), min_peak(Peak::Kind::kMin);
  EXPECT_EQ(abs_peak.value(), 0.0);
  EXPECT_EQ(max_peak.value(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(min_peak.value(), std::numeric_limits<double>::infinity());
  std::vector<bool> new_abs;
  for (int k = 0; k < 5; ++k) {
    new_abs.push_back(abs_peak.Observe(t[k], x[k], k));
    max_peak.Observe(t[k], x[k], k);
    min_peak.Observe(t[k], x[k], k);
  }
  // |x| = 3 first at t = 1 (wheel 1); the equal 3 at t = 3 is not a new peak
  EXPECT_EQ(abs_peak.value(), 3.0);
  EXPECT_EQ(abs_peak.t_s(), 1.0);
  EXPECT_EQ(abs_peak.where(), 1);
  EXPECT_EQ(new_abs, (std::vector<bool>{true, true, false, false, false}));
  EXPECT_EQ(max_peak.value(), 3.0);
  EXPECT_EQ(max_peak.t_s(), 3.0);
  EXPECT_EQ(max_peak.where(), 3);
  EXPECT_EQ(min_peak.value(), -3.0);
  EXPECT_EQ(min_peak.t_s(), 1.0);
  EXPECT_EQ(abs_peak.observations(), 5);
}

}  // namespace
}  // namespace rq::testing

namespace rq {
namespace {

// the results tables' writer against a hand-written table: quoting only where RFC 4180 needs
// it (a comma, a quote doubled, a line break), NaN as an empty cell, the formats as given
TEST(Recorder, CsvTableQuotesOnlyWhereNeeded) {
  CsvTable t({"a", "b,c", "d"});
  t.Number(0.5).Text("x,y").Integer(3).EndRow();
  t.Number(std::numeric_limits<double>::quiet_NaN()).Text("q\"r").Integer(-1).EndRow();
  t.Number(1.0 / 3.0, "%.3g").Text("").Text("two\nlines").EndRow();
  EXPECT_EQ(t.str(),
            "a,\"b,c\",d\n"
            "0.5,\"x,y\",3\n"
            ",\"q\"\"r\",-1\n"
            "0.333,,\"two\nlines\"\n");
  EXPECT_EQ(t.rows(), 3);
  // 17 digits by default: a double round-trips
  CsvTable u({"x"});
  u.Number(0.1).EndRow();
  EXPECT_EQ(std::stod(u.str().substr(2)), 0.1);
}

}  // namespace
}  // namespace rq
