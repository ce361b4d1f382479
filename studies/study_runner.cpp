#include "studies/study_runner.h"

#include <iostream>

#include "core/verify.h"
#include "studies/json_reader.h"
#include "studies/output_dir.h"
#include "studies/sdof_study.h"

namespace rq {

void RunStudyFile(const std::string& study_file, const std::string& out_dir, bool quiet) {
  const nlohmann::json root = ReadJsonFile(study_file);
  if (!root.is_object()) throw InputError(study_file + ": /: expected an object");
  if (!root.contains("study") || !root["study"].is_string())
    throw InputError(study_file + ": /study: expected one of \"sdof\", got " +
                     (root.contains("study") ? root["study"].dump() : std::string("nothing (missing)")));
  const std::string kind = root["study"].get<std::string>();
  if (kind == "sdof") {
    const SdofStudy study = ParseSdofStudy(root, study_file);
    OutputStage stage(out_dir);
    WriteTextFile(stage.File("study.json"), root.dump(2) + "\n");
    try {
      const auto summary = RunSdofStudy(study, stage, quiet);
      stage.Commit();
      if (!quiet)
        std::cerr << "railquake: sdof " << study.integrator.Label() << ": " << summary["steps"]
                  << " steps in " << summary["wall_s"].get<double>() << " s -> " << out_dir << "\n";
    } catch (const StepFailure&) {
      stage.Commit();
      throw;
    }
    return;
  }
  throw InputError(study_file + ": /study: expected one of \"sdof\", got \"" + kind + "\"");
}

}  // namespace rq
