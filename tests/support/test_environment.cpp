// Gives every test binary SKILLSYNTH_SOURCE_DIR and SKILLSYNTH_BINARY_DIR even
// when it runs outside ctest (or ctest's environment lacks them): ctest's
// per-test ENVIRONMENT cannot carry two variables through gtest_discover_tests.

#include <cstdlib>

#include "test_dirs.hpp"

namespace {

const bool kEnvironmentSet = [] {
  ::setenv("SKILLSYNTH_SOURCE_DIR", skillsynth::test::sourceDir(), 0);
  ::setenv("SKILLSYNTH_BINARY_DIR", skillsynth::test::binaryDir(), 0);
  return true;
}();

}  // namespace
