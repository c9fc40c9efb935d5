#include "io/run_dir.h"

#include <unistd.h>

#include <fstream>
#include <string>

#include "util/error.h"

namespace accattack {

namespace fs = std::filesystem;

StagedDir::StagedDir(fs::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) target_ = target_.parent_path();  // "out/" -> "out"
  staging_ = target_;
  staging_ += ".partial-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw InvalidInput("cannot create output folder " + staging_.string() + ": " + ec.message());
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::Commit() {
  std::error_code ec;
  fs::path old = target_;
  old += ".old-" + std::to_string(::getpid());
  const bool had_target = fs::exists(target_);
  if (had_target) {
    fs::rename(target_, old, ec);
    if (ec) throw SimulationError("cannot replace " + target_.string() + ": " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw SimulationError("cannot create " + target_.string() + ": " + ec.message());
  committed_ = true;
  if (had_target) fs::remove_all(old, ec);
}

void WriteFileAtomically(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw SimulationError("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw SimulationError("cannot rename " + tmp.string() + ": " + ec.message());
}

}  // namespace accattack
