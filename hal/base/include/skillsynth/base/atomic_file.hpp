#pragma once
// Output files appear whole or not at all: the text goes to a temporary file
// in the same directory (so the rename stays on one file system and is atomic)
// and is renamed over the target. Used by both sides (skillsynth-rt's report
// and histogram, every host command's output).
//
// Non-RT only.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace skillsynth::base {

/// Writes `content` to `path` atomically. On failure the target is left as it
/// was, the temporary file is removed, and std::runtime_error names the path.
void writeFileAtomically(const std::string& path, std::string_view content);

/// Several outputs of one command that appear all or none: each is written to
/// a temporary file beside its target first; commit() renames them all once
/// every one is complete. Files not committed are removed when the object goes
/// away (an exception on the way out leaves no output).
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  /// Writes `content` for `path`. Throws std::runtime_error naming the path.
  void stage(const std::string& path, std::string_view content);
  /// A temporary path beside `path` for another writer (gnuplot) to create;
  /// renamed over `path` on commit (it must exist by then).
  [[nodiscard]] std::string stagePath(const std::string& path);
  /// Renames every staged file over its target, in staging order. Throws
  /// std::runtime_error naming the path whose rename failed.
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (temporary, target)
};

}  // namespace skillsynth::base
