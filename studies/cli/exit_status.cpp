#include "studies/cli/exit_status.h"

#include <filesystem>
#include <new>
#include <nlohmann/json.hpp>

#include "core/verify.h"
#include "studies/output/stop_signal.h"

namespace rq {

int ExitStatusFor(std::exception_ptr error, const std::string& input, std::ostream& err) {
  const std::string prefix = input.empty() ? "" : input + ": ";
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    // a refusal from deep in a model builder may name no file: it gets the command's input
    // (an option's refusal, "--out ...", names the option instead)
    const std::string what = e.what();
    const bool named =
        input.empty() || what.find(input) != std::string::npos || what.rfind("--", 0) == 0;
    err << "railquake: error: " << (named ? "" : prefix) << what << "\n";
    return 2;
  } catch (const StepFailure& e) {
    err << "railquake: step failed: " << e.what() << "\n";
    return 3;
  } catch (const Interrupted& e) {
    err << "railquake: " << e.what() << ": an unfinished run wrote nothing (an earlier "
        << "result in its folder is untouched; a batch keeps its finished cases)\n";
    return 128 + e.signal();
  } catch (const std::bad_alloc&) {
    err << "railquake: error: model too large for memory: "
        << (input.empty() ? "(no input file)" : input)
        << " (docs/limits.md: --max-model-dofs, --max-steps)\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // the path is the file's or the folder's that could not be read or written
    err << "railquake: error: " << prefix << e.path1().string() << ": " << e.code().message()
        << " (" << e.what() << ")\n";
    return 2;
  } catch (const nlohmann::json::exception& e) {
    // a value read outside a JsonObject (a bug of ours to fix, but the input's fault)
    err << "railquake: error: " << prefix << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "railquake: internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    err << "railquake: internal error: an exception of unknown type\n";
    return 1;
  }
  return 1;  // not reached: rethrow_exception always throws
}

}  // namespace rq
