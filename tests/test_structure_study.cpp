// the "structure" study (studies/structure_study.h) through the command line: a mass on
// a ground spring under the seed's sine at its support, against the closed-form
// response of a damped oscillator to harmonic ground motion from rest; and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_runner.h"
#include "core/types.h"

namespace rq {
namespace {

constexpr double kMass = 1000.0;   // kg
constexpr double kFn = 2.0;        // Hz, natural frequency of the oscillator
constexpr double kStudyZeta = 0.05;
constexpr double kA = 5.4;         // m/s^2, seed §6.2
constexpr double kF = 1.0;         // Hz

// one node with a mass on a ground spring along y (x and z held; the rotations carry
// nothing and are dropped by the assembly).
std::string OscillatorModel() {
  const double k = kMass * std::pow(2 * kPi * kFn, 2);
  std::ostringstream os;
  os.precision(17);
  os << R"({ "model": "structure",
  "nodes": [ { "id": 1, "xyz_m": [0, 0, 0] } ],
  "materials": [], "sections": [],
  "masses": [ { "id": 1, "node": 1, "mass_kg": )" << kMass << R"( } ],
  "springs": [ { "id": 1, "node": 1, "dof": "uy", "stiffness_N_per_m": )" << k << R"( } ],
  "supports": [ { "node": 1, "fixed": ["ux", "uz"] } ],
  "groups": [ { "name": "top", "nodes": [1] } ] })";
  return os.str();
}

std::string Study(const std::string& reduction, const std::string& damping,
                  const std::string& integrator) {
  return R"({ "study": "structure", "model": "osc.json", "reduction": )" + reduction +
         R"(, "damping": )" + damping + R"(,
  "ground_motion": { "direction": "y",
                     "sine": { "amplitude_m_s2": 5.4, "frequency_hz": 1.0, "waves": 5 } },
  "integrator": )" + integrator + R"(, "t_end_s": 5.0, "output": { "every_s": 0.01 },
  "record": [ { "group": "top", "dof": "uy" } ] })";
}

// u'' + 2 zeta w u' + w^2 u = -A sin(W t), u(0) = u'(0) = 0 (Chopra (2012) §3.2):
//   u = e^(-zeta w t) (E1 sin wD t + E2 cos wD t) + C sin W t + D cos W t,
//   C = p (1 - r^2) / den, D = -p 2 zeta r / den, den = (1 - r^2)^2 + (2 zeta r)^2,
//   p = -A / w^2, r = W / w; E2 = -D, E1 = (zeta w E2 - C W) / wD.
// returns {u, a_abs} with a_abs = u'' + ug'' = -(2 zeta w u' + w^2 u).
std::pair<double, double> ClosedForm(double t) {
  const double w = 2 * kPi * kFn, big_w = 2 * kPi * kF, r = big_w / w;
  const double wd = w * std::sqrt(1 - kStudyZeta * kStudyZeta), p = -kA / (w * w);
  const double den = std::pow(1 - r * r, 2) + std::pow(2 * kStudyZeta * r, 2);
  const double c = p * (1 - r * r) / den, d = -p * 2 * kStudyZeta * r / den;
  const double e2 = -d, e1 = (kStudyZeta * w * e2 - c * big_w) / wd;
  const double ex = std::exp(-kStudyZeta * w * t), s = std::sin(wd * t), co = std::cos(wd * t);
  const double u = ex * (e1 * s + e2 * co) + c * std::sin(big_w * t) + d * std::cos(big_w * t);
  const double v = ex * ((-kStudyZeta * w * e1 - wd * e2) * s + (-kStudyZeta * w * e2 + wd * e1) * co) +
                   c * big_w * std::cos(big_w * t) - d * big_w * std::sin(big_w * t);
  return {u, -(2 * kStudyZeta * w * v + w * w * u)};
}

class StructureStudyCli : public testing::ScratchDirTest {
 protected:
  // max |error| of displacement and absolute acceleration over the run, each over
  // its peak.
  std::pair<double, double> RunAndCompare(const std::string& study) {
    Write("osc.json", OscillatorModel());
    const std::string file = Write("study.json", study);
    const auto r = testing::RunCli({"run", file, "--out", (dir_ / "out").string(), "--quiet"});
    EXPECT_EQ(r.status, 0) << r.output;
    std::ifstream csv(dir_ / "out" / "history.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "t_s,ug_acc_m_s2,top_node_1_uy_d,top_node_1_uy_v,top_node_1_uy_a_abs");
    double err_u = 0, err_a = 0, peak_u = 0, peak_a = 0;
    int rows = 0;
    while (std::getline(csv, line)) {
      std::vector<double> v;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
      const auto [u, a] = ClosedForm(v[0]);
      err_u = std::max(err_u, std::abs(v[2] - u));
      err_a = std::max(err_a, std::abs(v[4] - a));
      peak_u = std::max(peak_u, std::abs(u));
      peak_a = std::max(peak_a, std::abs(a));
      ++rows;
    }
    EXPECT_EQ(rows, 501);
    return {err_u / peak_u, err_a / peak_a};
  }
};

// exact scheme, m = 1, h = 1e-3: the load is linear over each step, so the error is the
// interpolation error of sin(W t), (W h)^2 / 8 = 4.9e-6 of its amplitude at most, and
// it does not accumulate (each step integrates its own chord exactly): 2e-5.
TEST_F(StructureStudyCli, ExactModalRunMatchesTheClosedFormOscillator) {
  const auto [eu, ea] = RunAndCompare(Study(R"({ "modes": 1 })", R"({ "modal": { "zeta": 0.05 } })",
                                            R"({ "method": "exact", "degree": 1, "dt_s": 1e-3 })"));
  std::printf("structure study, exact m1: max error / peak: displacement %.2e, abs. acc. %.2e\n", eu, ea);
  EXPECT_LT(eu, 2e-5);
  EXPECT_LT(ea, 2e-5);
}

// the full model by Newmark (average acceleration) with Rayleigh damping that is 5 % at
// 2 Hz exactly (f1 = the oscillator's frequency): the period error (w h)^2 / 12 = 1.3e-5
// builds a phase error of ~ w t 1.3e-5 = 8e-4 rad by t = 5 s on the transient part, so
// 2e-3 of the peak.
TEST_F(StructureStudyCli, NewmarkOnTheFullModelMatchesTheClosedFormOscillator) {
  const auto [eu, ea] =
      RunAndCompare(Study(R"("none")", R"({ "rayleigh": { "zeta": 0.05, "f1_hz": 2.0, "f2_hz": 10.0 } })",
                          R"({ "method": "newmark", "dt_s": 1e-3 })"));
  std::printf("structure study, newmark full: max error / peak: displacement %.2e, abs. acc. %.2e\n", eu, ea);
  EXPECT_LT(eu, 2e-3);
  EXPECT_LT(ea, 2e-3);
}

TEST_F(StructureStudyCli, BadStudiesAreRefusedAndWriteNothing) {
  Write("osc.json", OscillatorModel());
  const std::string exact = R"({ "method": "exact", "dt_s": 1e-3 })";
  const std::string modal = R"({ "modal": { "zeta": 0.05 } })";
  struct Case {
    std::string study, message;
  };
  std::string unknown_group = Study(R"({ "modes": 1 })", modal, exact);
  unknown_group.replace(unknown_group.find("\"top\""), 5, "\"piers\"");
  const std::vector<Case> cases = {
      {Study(R"("none")", R"({ "rayleigh": { "zeta": 0.05, "f1_hz": 1, "f2_hz": 3 } })", exact),
       "/reduction: expected a modal reduction"},
      {Study(R"("none")", modal, R"({ "method": "newmark", "dt_s": 1e-3 })"),
       "modal damping needs a modal reduction"},
      {Study(R"({ "modes": 5 })", modal, exact), "expected at most 1"},
      {unknown_group, "no node group \"piers\"; the model has top"},
  };
  for (const Case& c : cases) {
    const std::string file = Write("bad.json", c.study);
    const auto r = testing::RunCli({"run", file, "--out", (dir_ / "out").string(), "--quiet"});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out")) << c.message;
  }
}

}  // namespace
}  // namespace rq
