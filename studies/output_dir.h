// studies/output_dir.h: results are written into a staging folder beside the output
// folder and moved in by Commit(), so an interrupted or refused run never leaves a
// half-written file under the name the user asked for.
#pragma once

#include <filesystem>
#include <string>

namespace rq {

class OutputStage {
 public:
  explicit OutputStage(const std::filesystem::path& out_dir);
  ~OutputStage();  // removes the staging folder if Commit() was not called
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  // where to write `name` now.
  std::filesystem::path File(const std::string& name) const { return stage_ / name; }
  const std::filesystem::path& stage() const { return stage_; }
  const std::filesystem::path& out_dir() const { return out_; }
  // moves every staged file into the output folder (created if missing).
  void Commit();

 private:
  std::filesystem::path out_, stage_;
  bool committed_ = false;
};

// writes `text` to `file` atomically (temporary file + rename).
void WriteTextFile(const std::filesystem::path& file, const std::string& text);

}  // namespace rq
