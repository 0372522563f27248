#pragma once
// Output files appear whole or not at all: the text goes to a temporary file
// in the same directory (so the rename stays on one file system and is atomic)
// and is renamed over the target. Used by both sides (skillsynth-rt's report
// and histogram, every host command's output).
//
// Non-RT only.

#include <string>
#include <string_view>

namespace skillsynth::base {

/// Writes `content` to `path` atomically. On failure the target is left as it
/// was, the temporary file is removed, and std::runtime_error names the path.
void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace skillsynth::base
