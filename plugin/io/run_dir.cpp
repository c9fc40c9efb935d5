#include "io/run_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/out_dir.h"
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
  WriteOutMarker(staging_, OutKind::kRun);  // what lets a later run replace it (io/out_dir.h)
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void SyncToDisk(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SimulationError("cannot open " + path.string() + " to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw SimulationError("fsync of " + path.string() + " failed");
}

bool IsCompleteRun(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    const auto j = nlohmann::json::parse(in);
    return j.is_object() && j.value("complete", false) == true;
  } catch (...) {
    return false;
  }
}

namespace {
std::string TimeStamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}
}  // namespace

fs::path StagedDir::Commit(bool complete) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(staging_, ec)) {
    if (e.is_regular_file() || e.is_directory()) SyncToDisk(e.path());
  }
  SyncToDisk(staging_);
  const fs::path parent = fs::absolute(target_).parent_path();
  const bool had_target = fs::exists(target_);
  fs::path destination = target_;
  if (!complete && had_target && IsCompleteRun(target_)) {
    // Never let a failed run destroy a finished one: keep it beside.
    destination = target_;
    destination += ".failed-" + TimeStamp();
    for (int i = 2; fs::exists(destination); ++i) {
      destination = target_;
      destination += ".failed-" + TimeStamp() + "-" + std::to_string(i);
    }
    fs::rename(staging_, destination, ec);
    if (ec) throw SimulationError("cannot create " + destination.string() + ": " + ec.message());
  } else {
    fs::path old = target_;
    old += ".old-" + std::to_string(::getpid());
    if (had_target) {
      fs::rename(target_, old, ec);
      if (ec) throw SimulationError("cannot replace " + target_.string() + ": " + ec.message());
    }
    fs::rename(staging_, target_, ec);
    if (ec) throw SimulationError("cannot create " + target_.string() + ": " + ec.message());
    if (had_target) fs::remove_all(old, ec);
  }
  committed_ = true;
  SyncToDisk(parent);
  return destination;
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
  SyncToDisk(tmp);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw SimulationError("cannot rename " + tmp.string() + ": " + ec.message());
  SyncToDisk(fs::absolute(path).parent_path());
}

}  // namespace accattack
