#pragma once
// The source tree, the build tree and the programs the test binaries were
// configured for. They come from one generated file (tests/CMakeLists.txt),
// not from a compile definition on every test source: an absolute path on
// the command line of each test object made every one of them differ between
// two clones of the tree, so no compiler cache could share them between a CI
// run's fresh clone and the last one.

namespace skillsynth::test {

/// The project's source directory (config/, tests/data/, toolchain/ under it).
[[nodiscard]] const char* sourceDir() noexcept;
/// The build directory the tests were built in.
[[nodiscard]] const char* binaryDir() noexcept;
/// This build's host program `skillsynth` ("" in a build without it).
[[nodiscard]] const char* hostProgram() noexcept;
/// This build's `skillsynth-rt` ("" in a build without it).
[[nodiscard]] const char* rtProgram() noexcept;
/// This build's CAN drive simulator `skillsynth-drive-sim` ("" without it).
[[nodiscard]] const char* driveSimProgram() noexcept;

}  // namespace skillsynth::test
