// the command line's exit statuses for whatever escapes a command (docs/limits.md: exit
// statuses): every refusal of the input is 2 and names the command's input file, a failed
// step 3, a stop by signal N 128 + N, anything else 1 ("internal error"). each case throws
// the exception a real failure throws (the library's own, std::filesystem's, nlohmann's).
#include "studies/cli/exit_status.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/verify.h"
#include "studies/output/stop_signal.h"

namespace {

struct Outcome {
  int status;
  std::string message;
};

template <class F>
Outcome StatusOf(F&& thrower, const std::string& input = "study.json") {
  std::ostringstream err;
  try {
    thrower();
  } catch (...) {
    const int status = rq::ExitStatusFor(std::current_exception(), input, err);
    return {status, err.str()};
  }
  ADD_FAILURE() << "nothing was thrown";
  return {-1, ""};
}

bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(ExitStatus, ARefusalNamingNoFileGetsTheInputFile) {
  const Outcome o = StatusOf([] { throw rq::InputError("node 7 is not defined"); });
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.message, "railquake: error: study.json: node 7 is not defined\n");
}

TEST(ExitStatus, ARefusalThatNamesItsFileOrOptionIsNotPrefixedAgain) {
  const Outcome file = StatusOf([] { throw rq::InputError("study.json: /t_end_s: must be > 0"); });
  EXPECT_EQ(file.status, 2);
  EXPECT_EQ(file.message, "railquake: error: study.json: /t_end_s: must be > 0\n");
  const Outcome option = StatusOf([] { throw rq::InputError("--out x: is the study's folder"); });
  EXPECT_EQ(option.status, 2);
  EXPECT_EQ(option.message, "railquake: error: --out x: is the study's folder\n");
}

TEST(ExitStatus, AFailedStepIsThree) {
  const Outcome o = StatusOf([] { throw rq::StepFailure("force not finite at t = 0.5 s", 0.5, 500); });
  EXPECT_EQ(o.status, 3);
  EXPECT_TRUE(Has(o.message, "step failed: force not finite")) << o.message;
}

TEST(ExitStatus, AStopBySignalIs128PlusTheSignal) {
  EXPECT_EQ(StatusOf([] { throw rq::Interrupted(SIGTERM); }).status, 128 + SIGTERM);
  const Outcome o = StatusOf([] { throw rq::Interrupted(SIGINT); });
  EXPECT_EQ(o.status, 128 + SIGINT);
  EXPECT_TRUE(Has(o.message, "SIGINT")) << o.message;
}

TEST(ExitStatus, OutOfMemoryIsARefusalOfTheInput) {
  const Outcome o = StatusOf([] { throw std::bad_alloc(); });
  EXPECT_EQ(o.status, 2);
  EXPECT_TRUE(Has(o.message, "model too large for memory: study.json")) << o.message;
  EXPECT_TRUE(Has(StatusOf([] { throw std::bad_alloc(); }, "").message, "(no input file)"));
}

TEST(ExitStatus, AFileSystemErrorNamesTheInputAndThePath) {
  // the error std::filesystem itself throws: a folder made below a regular file
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "rq_exit_status_file";
  { std::ofstream(file) << "x"; }
  const Outcome o = StatusOf([&] { std::filesystem::create_directories(file / "sub"); });
  std::filesystem::remove(file);
  EXPECT_EQ(o.status, 2);
  EXPECT_TRUE(Has(o.message, "railquake: error: study.json: ")) << o.message;
  EXPECT_TRUE(Has(o.message, file.string())) << o.message;
  EXPECT_FALSE(Has(o.message, "internal")) << o.message;
}

TEST(ExitStatus, NlohmannErrorsAreRefusalsOfTheInput) {
  // a parse error and a type error, as nlohmann::json throws them
  const Outcome parse = StatusOf([] {
    const nlohmann::json j = nlohmann::json::parse("{\"a\": }");
    ADD_FAILURE() << j;
  });
  EXPECT_EQ(parse.status, 2);
  EXPECT_TRUE(Has(parse.message, "railquake: error: study.json: [json.exception.parse_error"))
      << parse.message;
  const Outcome type = StatusOf([] {
    const int n = nlohmann::json("text").get<int>();
    ADD_FAILURE() << n;
  });
  EXPECT_EQ(type.status, 2);
  EXPECT_TRUE(Has(type.message, "[json.exception.type_error")) << type.message;
}

TEST(ExitStatus, AnythingElseIsAnInternalError) {
  const Outcome o = StatusOf([] { throw std::logic_error("index out of range"); });
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.message, "railquake: internal error: index out of range\n");
  EXPECT_EQ(StatusOf([] { throw 42; }).status, 1);
}

}  // namespace
