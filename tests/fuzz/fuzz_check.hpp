#pragma once
// The fuzzers' assertion: a broken promise of the code under test stops the
// run with a message and an abort, which libFuzzer reports as a crash and
// saves the input for (asserts are not used: they vanish under NDEBUG).

#include <cstdio>
#include <cstdlib>

#define SKILLSYNTH_FUZZ_CHECK(cond)                                                      \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
