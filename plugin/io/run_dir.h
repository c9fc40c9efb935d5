#pragma once

#include <filesystem>

namespace accattack {

// An output folder written atomically: files go to a staging folder next to the target
// ("<dir>.partial-<pid>"); Commit() replaces the target as a whole. Without Commit() the
// staging folder is removed, so a failed run leaves nothing half-written.
class StagedDir {
 public:
  explicit StagedDir(std::filesystem::path target);
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  ~StagedDir();

  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace accattack
