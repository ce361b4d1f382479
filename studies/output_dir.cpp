#include "studies/output_dir.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "core/verify.h"

namespace fs = std::filesystem;

namespace rq {

OutputStage::OutputStage(const fs::path& out_dir) : out_(fs::absolute(out_dir)) {
  const fs::path parent = out_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError("--out " + out_.string() + ": cannot create " + parent.string() + ": " + ec.message());
  if (fs::exists(out_) && !fs::is_directory(out_))
    throw InputError("--out " + out_.string() + ": exists and is not a folder");
  std::string name = ".";  // (built step by step: g++ 12 warns falsely on "." + string)
  name += out_.filename().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  stage_ = parent / name;
  fs::remove_all(stage_, ec);
  fs::create_directories(stage_, ec);
  if (ec) throw InputError("--out " + out_.string() + ": cannot create " + stage_.string() + ": " + ec.message());
}

OutputStage::~OutputStage() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(stage_, ec);
  }
}

void OutputStage::Commit() {
  fs::create_directories(out_);
  for (const auto& entry : fs::directory_iterator(stage_)) {
    const fs::path target = out_ / entry.path().filename();
    std::error_code ec;
    if (fs::is_directory(target) && !fs::is_directory(entry.path())) fs::remove_all(target);
    if (fs::is_directory(entry.path()) && fs::exists(target)) fs::remove_all(target);
    fs::rename(entry.path(), target, ec);
    if (ec) throw std::runtime_error("cannot move " + entry.path().string() + " to " + target.string() + ": " + ec.message());
  }
  fs::remove_all(stage_);
  committed_ = true;
}

void WriteTextFile(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    if (!out) throw std::runtime_error("error writing " + tmp.string());
  }
  fs::rename(tmp, file);
}

}  // namespace rq
