#pragma once

#include <filesystem>
#include <string>

namespace accattack {

// An output folder written atomically: files go to a staging folder next to the target
// ("<dir>.partial-<pid>"); Commit() puts it in place. Without Commit() the staging folder is
// removed, so a run refused before it started leaves nothing half-written. The folder holds
// the run marker (io/out_dir.h); the target must have passed CheckOutDir.
class StagedDir {
 public:
  explicit StagedDir(std::filesystem::path target);
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  ~StagedDir();

  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  // Syncs every file and the folder to disk, then: a complete run replaces the target as a
  // whole; an incomplete one (failed, interrupted) replaces it only if the target is not itself
  // a complete run (its summary.json says "complete": true); otherwise it is kept beside it as
  // "<dir>.failed-<YYYYmmdd-HHMMSS>". Returns where the folder now is.
  std::filesystem::path Commit(bool complete = true);

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically and durably: a temporary file in the same folder, fsync,
// rename, fsync of the folder.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);
// fsync of a file or a folder (throws SimulationError when it fails).
void SyncToDisk(const std::filesystem::path& path);
// True if `dir` holds a summary.json that says "complete": true.
bool IsCompleteRun(const std::filesystem::path& dir);

}  // namespace accattack
