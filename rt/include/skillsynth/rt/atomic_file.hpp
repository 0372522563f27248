#pragma once
// Whole-file writes that never leave half a file: write `path`.tmp.<pid>,
// flush, rename over `path`. Non-RT (set-up and report time only).

#include <string>

namespace skillsynth::rt {

/// Replaces `path` with `contents`. Throws std::runtime_error naming the path
/// and the errno text on failure (the temporary file is removed).
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace skillsynth::rt
