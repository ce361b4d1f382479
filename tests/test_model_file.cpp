// the structure model file and `railquake modes`: a cantilever column read from JSON
// against the Euler-Bernoulli closed form, the outputs, and the refused models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "tests/cli_runner.h"

namespace fs = std::filesystem;

namespace {

using rq::testing::RunCli;
using rq::testing::CliResult;

// a 10 m steel pipe column fixed at its base, n_el beam elements, no added mass
nlohmann::json Column(int n_el) {
  nlohmann::json m = {{"model", "structure"},
                      {"materials", {{{"id", 1}, {"E_Pa", 2.1e11}, {"nu", 0.3}, {"density_kg_per_m3", 7850}}}},
                      {"sections", {{{"id", 1}, {"shape", "pipe"}, {"d_m", 0.8}, {"t_m", 0.02}}}},
                      {"supports", {{{"node", 0}, {"fixed", "all"}}}}};
  for (int i = 0; i <= n_el; ++i)
    m["nodes"].push_back({{"id", i}, {"xyz_m", {0.0, 0.0, 10.0 * i / n_el}}});
  for (int e = 0; e < n_el; ++e)
    m["beams"].push_back({{"id", e}, {"nodes", {e, e + 1}}, {"material", 1}, {"section", 1},
                          {"reference", {1.0, 0.0, 0.0}}});
  return m;
}

class ModesCli : public rq::testing::ScratchDirTest {
 protected:
  std::string Write(const nlohmann::json& j) { return ScratchDirTest::Write("model.json", j.dump(1)); }
  void ExpectRefused(const nlohmann::json& j, const std::string& message) {
    const fs::path out = dir_ / "out";
    const CliResult r = RunCli({"modes", Write(j), "--out", out.string()});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << "wanted '" << message << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
};

TEST_F(ModesCli, ColumnFrequenciesMatchTheCantileverClosedForm) {
  const fs::path out = dir_ / "out";
  const CliResult r = RunCli({"modes", Write(Column(20)), "--out", out.string(), "--modes", "6"});
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j;
  std::ifstream(out / "modes.json") >> j;
  const auto f = j["frequencies_hz"].get<std::vector<double>>();
  ASSERT_EQ(f.size(), 6u);
  for (size_t i = 1; i < f.size(); ++i) EXPECT_GE(f[i], f[i - 1]);
  // f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)); the pipe bends alike in x and
  // y, so modes come in pairs: 1-2 the first bending mode, 3-4 the second
  const double d = 0.8, t = 0.02, di = d - 2 * t;
  const double area = std::numbers::pi / 4 * (d * d - di * di);
  const double inertia = std::numbers::pi / 64 * (std::pow(d, 4) - std::pow(di, 4));
  const double c = std::sqrt(2.1e11 * inertia / (7850 * area)) / (2 * std::numbers::pi * 100.0);
  const double f1 = 1.87510407 * 1.87510407 * c, f2 = 4.69409113 * 4.69409113 * c;
  // 20 Euler-Bernoulli elements: ~1e-6 (mode 1) and ~2e-5 (mode 2) relative; the issue
  // asks 0.5 %
  EXPECT_NEAR(f[0], f1, 5e-3 * f1);
  EXPECT_NEAR(f[1], f1, 5e-3 * f1);
  EXPECT_NEAR(f[2], f2, 5e-3 * f2);
  EXPECT_NEAR(f[3], f2, 5e-3 * f2);
  EXPECT_TRUE(j["effective_mass_kg"].contains("x"));
  std::ifstream csv(out / "mode_shapes.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "node,dof,mode_1,mode_2,mode_3,mode_4,mode_5,mode_6");
  std::ifstream vtu(out / "modes.vtu");
  std::string text((std::istreambuf_iterator<char>(vtu)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"mode_6\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPoints=\"21\" NumberOfCells=\"20\""), std::string::npos);
}

TEST_F(ModesCli, FmaxKeepsEveryModeUpToTheFrequency) {
  const fs::path out = dir_ / "out";
  const CliResult r = RunCli({"modes", Write(Column(20)), "--out", out.string(), "--fmax", "60"});
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j;
  std::ifstream(out / "modes.json") >> j;
  const auto f = j["frequencies_hz"].get<std::vector<double>>();
  ASSERT_FALSE(f.empty());
  EXPECT_LE(f.back(), 60.0);
  // the closed form above puts two bending pairs below 60 Hz (8.0 and 50.0 Hz); the
  // next modes are torsion (sqrt(G/rho)/(4 L) = 80 Hz) and the third pair (140 Hz)
  EXPECT_EQ(f.size(), 4u);
}

TEST_F(ModesCli, UnknownNodeIsRefusedNamingTheBeam) {
  auto m = Column(4);
  m["beams"][2]["nodes"] = {2, 99};
  // the beam's JSON path, at parse time (the assembly said "beam 2: node 99 is not defined")
  ExpectRefused(m, "model.json: /beams/2/nodes: expected ids of nodes defined in /nodes (node 99 is not)");
}

TEST_F(ModesCli, UnknownKeyIsRefusedWithItsPath) {
  auto m = Column(4);
  m["beams"][1]["referense"] = {1.0, 0.0, 0.0};
  ExpectRefused(m, "/beams/1/referense: unknown key");
}

TEST_F(ModesCli, BadDofNameIsRefused) {
  auto m = Column(4);
  m["supports"][0]["fixed"] = {"ux", "uq"};
  ExpectRefused(m, "/supports/0/fixed: expected \"all\" or dof names");
}

// a second entry with an id of its list is refused at its own path (a duplicate beam id
// was accepted, a duplicate node id was refused as "node 1 is not defined")
TEST_F(ModesCli, DuplicateIdsAreRefusedAtTheSecondEntry) {
  auto m = Column(4);
  m["beams"][2]["id"] = 1;
  ExpectRefused(m, "model.json: /beams/2/id: expected an id no earlier entry of /beams has (1 is used twice)");
  m = Column(4);
  m["nodes"][3]["id"] = 0;
  ExpectRefused(m, "model.json: /nodes/3/id: expected an id no earlier entry of /nodes has (0 is used twice)");
  m = Column(4);
  m["materials"].push_back(m["materials"][0]);
  ExpectRefused(m, "model.json: /materials/1/id: expected an id no earlier entry of /materials has");
}

// the core's element checks run while the entry is read, so their refusals carry its path
// (they named the element by its id only: "beam 2: zero length")
TEST_F(ModesCli, ElementChecksNameTheEntry) {
  auto m = Column(4);
  m["nodes"][3]["xyz_m"] = m["nodes"][2]["xyz_m"];  // beam 2 joins two nodes at one point
  ExpectRefused(m, "model.json: /beams/2: beam 2: zero length");
  m = Column(4);
  m["beams"][1]["reference"] = {0.0, 0.0, 2.0};  // along the beam's axis
  ExpectRefused(m, "model.json: /beams/1: beam 1: reference vector");
  m = Column(4);
  m["materials"][0].erase("nu");  // a beam needs G: neither G_Pa nor nu
  ExpectRefused(m, "model.json: /beams/0: material 1: needs a shear modulus");
  // a shell whose corners lie on one line
  m = Column(4);
  for (int k = 0; k < 4; ++k) m["nodes"].push_back({{"id", 100 + k}, {"xyz_m", {1.0 * k, 5.0, 0.0}}});
  m["shells"] = {{{"id", 7}, {"nodes", {100, 101, 102, 103}}, {"material", 1}, {"thickness_m", 0.01}}};
  ExpectRefused(m, "model.json: /shells/0: shell 7 is degenerate");
}

TEST_F(ModesCli, RigidLinkChainsAndSelfLinksAreRefusedWithTheirPath) {
  auto m = Column(4);
  m["nodes"].push_back({{"id", 100}, {"xyz_m", {1.0, 0.0, 10.0}}});
  m["nodes"].push_back({{"id", 101}, {"xyz_m", {2.0, 0.0, 10.0}}});
  m["rigid_links"] = {{{"id", 0}, {"master", 4}, {"slave", 100}}, {{"id", 1}, {"master", 100}, {"slave", 101}}};
  ExpectRefused(m, "model.json: /rigid_links/1/master: expected a node that is no link's slave");
  m["rigid_links"] = {{{"id", 0}, {"master", 4}, {"slave", 4}}};
  ExpectRefused(m, "model.json: /rigid_links/0/slave: expected a node other than the master");
  m["rigid_links"] = {{{"id", 0}, {"master", 4}, {"slave", 100}}, {{"id", 1}, {"master", 3}, {"slave", 100}}};
  ExpectRefused(m, "model.json: /rigid_links/1/slave: expected a node no earlier link has as its slave");
  // a supported slave: refused at the support
  m["rigid_links"] = {{{"id", 0}, {"master", 4}, {"slave", 100}}};
  m["supports"].push_back({{"node", 100}, {"fixed", {"ux"}}});
  ExpectRefused(m, "model.json: /supports/1/node: expected a node that is no rigid link's slave");
}

// a node spring between nodes apart across its axis, and a rail line with a zero-length
// element, at their entries (the assembly named them by id: "node spring 0: ...")
TEST_F(ModesCli, NodeSpringAndRailLineChecksNameTheEntry) {
  auto m = Column(4);
  m["nodes"].push_back({{"id", 100}, {"xyz_m", {1.0, 0.0, 10.0}}});
  m["node_springs"] = {{{"id", 0}, {"nodes", {4, 100}}, {"dof", "uy"}, {"stiffness_N_per_m", 1e6}}};
  ExpectRefused(m, "model.json: /node_springs/0: node spring 0: nodes 4 and 100 are 1 m apart across its uy axis");
  m = Column(4);
  m["rail_lines"] = {{{"id", 3}, {"nodes", {0, 1, 1, 2}}, {"material", 1}, {"section", 1}, {"up", {1.0, 0.0, 0.0}}}};
  ExpectRefused(m, "model.json: /rail_lines/0: beam 3: zero length");
}

// modes the mass matrix cannot carry are refused (exit 2), not an internal error (exit 1):
// a column of density 0 has no mass at all, with one point mass it has 3 DOFs of mass
TEST_F(ModesCli, ModesWithoutMassAreRefused) {
  auto m = Column(4);
  m["materials"][0]["density_kg_per_m3"] = 0.0;
  ExpectRefused(m, "modal analysis: the eigensolver failed");
  m["masses"] = {{{"id", 0}, {"node", 4}, {"mass_kg", 5000.0}}};
  ExpectRefused(m, "asked for has no mass");
}

// a step the exact modal transfer cannot cross for a mode is refused when the run starts,
// naming the step's JSON path and the mode (it was refused inside the transfer, naming
// neither). the column's third mode is 229.4 rad/s: 1e4 s * 229.4 rad/s > 1e6
TEST_F(ModesCli, ExactStepTooLongForAModeNamesTheModeAndThePath) {
  nlohmann::json s;
  std::ifstream(std::string(RAILQUAKE_SOURCE_DIR) + "/data/studies/column_sine.json") >> s;
  s["model"] = std::string(RAILQUAKE_SOURCE_DIR) + "/data/structures/column.json";
  s["integrator"]["dt_s"] = 1e4;
  s["t_end_s"] = 2e4;
  s["output"]["every_s"] = 1e4;
  const std::string study = ScratchDirTest::Write("study.json", s.dump(1));
  const CliResult r = RunCli({"run", study, "--out", (dir_ / "out").string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("study.json: /integrator/dt_s: a step of 10000 s is too long for mode 3 of 6"),
            std::string::npos) << r.output;
}

// a reduction to fmax that needs more than the first batch of modes says so, batch by
// batch (all the modes of a big model took minutes without a word); --quiet keeps it quiet
TEST_F(ModesCli, ModesBeyondTheFirstBatchShowProgress) {
  nlohmann::json s;
  std::ifstream(std::string(RAILQUAKE_SOURCE_DIR) + "/data/studies/column_sine.json") >> s;
  s["model"] = std::string(RAILQUAKE_SOURCE_DIR) + "/data/structures/column.json";
  s["reduction"] = {{"fmax_hz", 1e5}};
  s["damping"] = {{"modal", {{"zeta", 0.05}}}};
  s["t_end_s"] = 0.01;
  s["integrator"]["dt_s"] = 1e-5;  // omega dt about 6 for the highest mode: the transfer's doublings
  s["output"]["every_s"] = 1e-3;
  const std::string study = ScratchDirTest::Write("study.json", s.dump(1));
  CliResult r = RunCli({"run", study, "--out", (dir_ / "out").string()});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("railquake: modes: 20 found, the highest at "), std::string::npos) << r.output;
  r = RunCli({"run", study, "--out", (dir_ / "out_quiet").string(), "--quiet"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("railquake: modes:"), std::string::npos) << r.output;
}

TEST_F(ModesCli, UnsupportedStructureIsRefusedBeforeTheEigenSolve) {
  auto m = Column(4);
  m.erase("supports");
  ExpectRefused(m, "rigid-body mode or a mechanism");
}

}  // namespace
