// tests/test_fuzz_regressions.cpp: one test per input the reader fuzz targets (tests/fuzz,
// docs/fuzz.md) found refused other than with an InputError (an exception the command line
// reports as an internal error, a crash, undefined behaviour, a value the run cannot use):
// the reader now refuses it with an InputError that names the file and the JSON path or the
// line, and the value.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "railquake_config.h"
#include "studies/io/profile_io.h"
#include "core/excitation/ground_motion.h"
#include "core/verify.h"
#include "studies/io/ground_motion_file.h"
#include "studies/io/json_reader.h"
#include "studies/io/model_file.h"
#include "studies/io/wheel_rail_file.h"

namespace rq {
namespace {

namespace fs = std::filesystem;

class FuzzRegressions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rq_test_fuzz_regressions_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // the InputError's message of f, or "" (and a failure) when it throws nothing or another type
  template <class F>
  static std::string InputErrorOf(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      return "";
    }
    ADD_FAILURE() << "no error";
    return "";
  }
  fs::path dir_;
};

bool Has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// fuzz_profile_json: "z_down": null was nlohmann's type_error (exit 1, no file, no path)
TEST_F(FuzzRegressions, ProfileJsonFlagOfTheWrongTypeNamesItsPath) {
  Write("rail.dat", "-10 -0.2\n0 0\n10 -0.2\n");
  const std::string file = Write(
      "p.json", R"({"units": "mm", "table": {"file": "rail.dat", "z_down": null}})");
  const std::string e = InputErrorOf([&] { contact::LoadProfileJson(file); });
  EXPECT_TRUE(Has(e, file + "/table/z_down")) << e;
  EXPECT_TRUE(Has(e, "true or false")) << e;
}

// a profile description nested 100000 deep: refused while parsing, before any recursive walk
TEST_F(FuzzRegressions, ProfileJsonNestedTooDeepIsRefused) {
  const std::string file = Write("deep.json", "{\"cant\": " + std::string(100000, '[') +
                                                   std::string(100000, ']') + "}");
  const std::string e = InputErrorOf([&] { contact::LoadProfileJson(file); });
  EXPECT_TRUE(Has(e, file)) << e;
  EXPECT_TRUE(Has(e, "nested deeper than 64")) << e;
}

// fuzz_profile_simpack: "type = 1e300" was converted to int before the check (undefined)
TEST_F(FuzzRegressions, SimpackTypeBeyondIntIsRefused) {
  const std::string file = Write(
      "w.prw",
      "header.begin\n type = 1e300\nheader.end\nspline.begin\n point.begin\n"
      "  -10 0.2\n  0 0\n  10 0.2\n point.end\nspline.end\n");
  const std::string e = InputErrorOf([&] { contact::ReadSimpackProfile(file); });
  EXPECT_TRUE(Has(e, file)) << e;
  EXPECT_TRUE(Has(e, "header type = 1e300, expected 0 (rail) or 1 (wheel)")) << e;
}

// fuzz_model_file: a node id of 1e20 in an element's "nodes" was converted to int before the
// check (undefined)
TEST_F(FuzzRegressions, ModelNodeIdBeyondIntIsRefusedWithItsPath) {
  const std::string file = Write("m.json", R"({"model": "structure",
    "nodes": [{"id": 0, "xyz_m": [0, 0, 0]}, {"id": 1, "xyz_m": [0, 0, 1]}],
    "materials": [{"id": 1, "E_Pa": 2e11, "nu": 0.3}],
    "sections": [{"id": 1, "A_m2": 0.01, "Iy_m4": 1e-5, "Iz_m4": 1e-5, "J_m4": 2e-5}],
    "beams": [{"id": 1, "nodes": [0, 1e20], "material": 1, "section": 1,
               "reference": [1, 0, 0]}]})");
  const std::string e = InputErrorOf([&] { ReadModelFile(file); });
  EXPECT_TRUE(Has(e, file + ": /beams/0/nodes")) << e;
  EXPECT_TRUE(Has(e, "1e+20")) << e;
}

// fuzz_model_file (1e6-input run, 25 Dec 2026): the paper viaduct with its rail pads at
// "spacing_m": 1e-300 crashed (SIGSEGV): the pad count 4e301 was converted to int before any
// size check (undefined; an empty list then read at its end)
TEST_F(FuzzRegressions, ViaductPadSpacingThatAsksTooManyNodesIsRefusedWithItsPath) {
  std::ifstream in(std::string(RAILQUAKE_SOURCE_DIR) + "/data/structures/paper_viaduct.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "\"spacing_m\": 0.625";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"spacing_m\": 1e-300");
  const std::string file = Write("v.json", text);
  const std::string e = InputErrorOf([&] { ReadModelFile(file); });
  EXPECT_TRUE(Has(e, file + ": /rail/pads/spacing_m")) << e;
  EXPECT_TRUE(Has(e, "--max-model-dofs")) << e;
}

// fuzz_ground_motion: a text record at "dt_s": 1e308 was read into a record whose end time
// is infinite (every sample finite): the run would interpolate at inf
TEST_F(FuzzRegressions, RecordOfInfiniteDurationIsRefusedWithItsPath) {
  Write("r.txt", "0.1\n0.2\n0.3\n");
  const std::string study = Write(
      "gm.json", R"({"direction": "z", "record": {"file": "r.txt", "format": "text",
                    "dt_s": 1e308, "units": "gal"}})");
  const nlohmann::json root = ReadJsonFile(study);
  JsonObject gm(root, study, "");
  const GroundMotionDescription d = ParseGroundMotion(gm, study);
  const std::string e = InputErrorOf([&] { LoadGroundMotion(d); });
  EXPECT_TRUE(Has(e, study + ": /record/file")) << e;
  EXPECT_TRUE(Has(e, "beyond the range of a double")) << e;
  // the same for any record: at dt 1e200 the displacement after one step, ~dt^2 / 2 a,
  // is beyond the range of a double although every sample is finite
  const std::string e2 = InputErrorOf([&] { excitation::GroundMotion(1e200, {1.0, 1.0}); });
  EXPECT_TRUE(Has(e2, "the displacement inf m")) << e2;
}

}  // namespace
}  // namespace rq

namespace rq {
namespace {

// fuzz_wheel_rail: a profile path longer than the system allows made std::filesystem::exists
// throw filesystem_error "File name too long" (exit 1); it is now "no such profile file",
// naming the path
TEST_F(FuzzRegressions, ProfilePathTooLongForTheSystemIsRefused) {
  const std::string name = std::string(5000, 'x') + ".prw";
  const nlohmann::json root = {
      {"wheel_rail", {{"profiles", {{"wheel", name}, {"rail", "rail.prr"}}}}}};
  const std::string source = (dir_ / "study.json").string();
  const std::string msg = InputErrorOf([&] {
    JsonObject top(root, source, "");
    ParseWheelRailSetup(top, source);
  });
  EXPECT_TRUE(Has(msg, "no such profile file")) << msg;
  EXPECT_TRUE(Has(msg, name)) << msg;
}

}  // namespace
}  // namespace rq
