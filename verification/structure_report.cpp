#include "verification/structure_report.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "studies/io/viaduct_file.h"
#include "studies/output/output_dir.h"
#include "verification/baseline.h"
#include "verification/beam_checks.h"
#include "verification/check.h"
#include "verification/nonlinear_spring_checks.h"
#include "verification/rail_checks.h"
#include "verification/shell_checks.h"
#include "verification/solid_checks.h"
#include "verification/viaduct_checks.h"

namespace rq {
namespace {

using verification::Check;
using verification::Checks;

std::string SciFigure(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void AddCheckFigures(const Checks& checks, verification::Figures& figures) {
  for (const Check& c : checks) {
    const std::string name = c.group + ": " + c.name;
    figures.push_back({name, c.Exercised() ? c.computed : std::nan(""), c.unit});
    if (!c.at_least) figures.push_back({name + " [error]", c.Exercised() ? c.Error() : std::nan(""), "-"});
  }
}

int RunChecksReport(const std::string& title, const std::string& command,
                    const std::string& report_file, const CheckSources& sources,
                    const std::string& out_dir, bool quiet, const MarkdownSections& sections,
                    const ReportBaseline& baseline) {
  OutputStage stage(out_dir);
  std::ostringstream md;
  nlohmann::json all = nlohmann::json::array();
  verification::Figures figures;
  int failed = 0, total = 0, expected_total = 0, not_exercised = 0, miscounted = 0;
  md << "# " << title << "\n\n"
     << "Each row: what railquake computed, the independent answer it is held against, the "
        "error (relative unless marked abs., or a lower bound marked >=) and its limit. A check "
        "whose quantity did not occur or is not a number is \"not exercised\" and fails.\n";
  for (const CheckSource& source : sources) {
    const auto t0 = std::chrono::steady_clock::now();
    const Checks checks = source.run();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    md << "\n## " << source.title << " (" << SciFigure(wall) << " s)\n\n"
       << "| check | reference | computed | expected | error | limit | |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const Check& c : checks) {
      ++total;
      if (!c.Passed()) ++failed;
      if (!c.Exercised()) ++not_exercised;
      const std::string kind = c.at_least ? ">= " : c.absolute ? "abs. " : "";
      md << "| " << c.name << " | " << c.reference << " | " << SciFigure(c.computed) << " " << c.unit
         << " | " << (c.at_least ? std::string("-") : SciFigure(c.expected)) << " | "
         << (c.Exercised() ? SciFigure(c.Error()) : std::string("-")) << " | " << kind << SciFigure(c.limit)
         << " | " << (c.Passed() ? "PASS" : c.Exercised() ? "**FAIL**" : "**FAIL (not exercised)**")
         << " |\n";
      all.push_back({{"group", c.group}, {"name", c.name}, {"reference", c.reference},
                     {"computed", std::isfinite(c.computed) ? nlohmann::json(c.computed) : nlohmann::json(nullptr)},
                     {"expected", std::isfinite(c.expected) ? nlohmann::json(c.expected) : nlohmann::json(nullptr)},
                     {"error", c.Exercised() ? nlohmann::json(c.Error()) : nlohmann::json(nullptr)},
                     {"limit", c.limit}, {"absolute", c.absolute}, {"at_least", c.at_least},
                     {"unit", c.unit}, {"exercised", c.Exercised()}, {"passed", c.Passed()}});
    }
    AddCheckFigures(checks, figures);
    const int k = static_cast<int>(checks.size());
    expected_total += source.expected;
    if (k != source.expected) ++miscounted;
    md << "\nchecks: " << k << " of " << source.expected
       << (k == source.expected ? "" : " **FAIL: a check dropped out or was added uncounted**")
       << "\n";
    if (!quiet) std::cerr << "railquake: verify " << command << ": " << source.title << " done in " << wall << " s\n";
  }
  for (const auto& [title_s, make] : sections) {
    const auto t0 = std::chrono::steady_clock::now();
    md << "\n## " << title_s << "\n\n" << make();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet) std::cerr << "railquake: verify " << command << ": " << title_s << " done in " << wall << " s\n";
  }
  if (baseline.figures) {
    const verification::Figures more = baseline.figures();
    figures.insert(figures.end(), more.begin(), more.end());
  }
  const verification::BaselineDiff diff = verification::DiffBaseline(figures, baseline.file);
  md << "\n## the measured figures against their baseline\n\n" << diff.Markdown();
  md << "\nchecks: " << total << " of " << expected_total << (total == expected_total ? "" : " (**FAIL**)")
     << "; " << total - failed << " of " << total << " checks pass";
  if (not_exercised > 0) md << " (" << not_exercised << " not exercised)";
  const int rows = static_cast<int>(diff.rows.size());
  if (diff.file_missing)
    md << "; baseline: none (FAIL).\n";
  else
    md << "; baseline: " << rows - diff.Failed() << " of " << rows << " figures within tolerance.\n";
  WriteTextFile(stage.File(report_file), md.str());
  WriteTextFile(stage.File("checks.json"), all.dump(2) + "\n");
  WriteTextFile(stage.File("figures.json"), verification::FiguresJson(figures));
  stage.Commit();
  std::cout << md.str();
  return failed + miscounted + diff.Failed();
}

int RunStructureReport(const std::string& out_dir, bool quiet, const std::string& baseline) {
  // the viaduct's study is kept for its measured figures (README: the pier-top
  // acceleration, the drift of the full model)
  verification::ViaductStudy viaduct;
  bool viaduct_ran = false;
  // the number of checks each section produces: every check of the producers is made
  // unconditionally (one not exercised when its quantity is missing), so these are fixed
  const CheckSources sources = {
      {"beams, bars and frames", verification::BeamChecks, 15},
      {"flat shell (plates, patch tests, convergence)", verification::ShellChecks, 53},
      {"8-node solid (patch test, cantilever, convergence)", verification::SolidChecks, 19},
      {"rail and track lines, foundations, static correction", verification::RailChecks, 50},
      {"nonlinear springs (laws, elasto-plastic and gap oscillators)",
       verification::NonlinearSpringChecks, 45},
      {"the seed's viaduct (§6.2, Fig. 9-10), structure alone",
       [&] {
         viaduct = verification::RunViaductStudy(
             ReadViaductFile(verification::PaperViaductFile()));
         viaduct_ran = true;
         return verification::ViaductChecks(viaduct);
       },
       verification::kViaductCheckCount},
  };
  ReportBaseline b;
  b.file = baseline.empty() ? verification::DefaultBaselineFile("structure", false) : baseline;
  b.figures = [&] {
    const double nan = std::nan("");
    const auto v = [&](double x) { return viaduct_ran ? x : nan; };
    return verification::Figures{
        {"viaduct: first transverse frequency", v(viaduct.f1_transverse_hz), "Hz"},
        {"viaduct: peak transverse acceleration, top of pier 3 (modal)", v(viaduct.peak_top_m_s2), "m/s^2"},
        {"viaduct: pier-3 top / input peak acceleration", v(viaduct.ratio), "-"},
        {"viaduct: peak pier-3 top drift (full model, Newmark)", v(viaduct.newmark_peak_drift_m), "m"},
        {"viaduct: pier-3 top drift, modal vs full model, max difference", v(viaduct.modal_vs_full_m), "m"},
    };
  };
  return RunChecksReport("Structure verification", "structure", "structure_report.md", sources,
                         out_dir, quiet, {}, b);
}

}  // namespace rq
