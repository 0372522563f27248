#pragma once
// Output files appear whole or not at all (DESIGN.md, "Bad input"): the text
// goes to a temporary file in the same directory (so the rename stays on one
// file system and is atomic) and is renamed over the target.
//
// Non-RT only.

#include <string>
#include <string_view>

namespace skillsynth::host {

/// Writes `content` to `path` atomically. On failure the target is left as it
/// was, the temporary file is removed, and std::runtime_error names the path.
void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace skillsynth::host
