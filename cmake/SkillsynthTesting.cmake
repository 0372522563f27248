include(GoogleTest)

# skillsynth_add_gtest(<name> LABEL <label> SOURCES <src...> LIBS <lib...> [TIMEOUT <s>] [SERIAL]
#                      [THREADS])
# One GoogleTest executable; each TEST becomes a ctest entry carrying the label
# (unit, bench, integration, rtvm), so `ctest -L unit` selects a tier.
# SERIAL: its tests run alone (ctest RUN_SERIAL), for a test that loads the
# machine on purpose and would disturb the timing of the others.
# THREADS: the code under test shares memory between threads (the RT thread
# and its mailboxes, DDS listeners, a server's workers), so the executable
# joins `skillsynth_tests_threads`, the set the ThreadSanitizer checker builds
# and runs (scripts/test-checkers). Single-threaded numerics (kinematics,
# learning, trajectories) are left to the AddressSanitizer checker: TSan would
# only make them slower. Not a second ctest label: gtest_discover_tests (CMake
# 3.25) splits a label list into separate property arguments.
# SKILLSYNTH_TEST_TIMEOUT_SCALE: every test's ctest timeout times this. The
# sanitizer presets set 3: Eigen-heavy tests at -O1 with ASan run 20-40x
# slower than at -O2 (the iiwa 7 embodiment test: 4 s in ci, over 120 s under
# ASan at load 7), which is time, not a finding.
set(SKILLSYNTH_TEST_TIMEOUT_SCALE 1 CACHE STRING "multiplies every test's timeout")

function(skillsynth_add_gtest name)
  cmake_parse_arguments(ARG "SERIAL;THREADS" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  set(_serial)
  if(ARG_SERIAL)
    set(_serial RUN_SERIAL TRUE)
  endif()
  if(ARG_THREADS)
    set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_TESTS_threads ${name})
  endif()
  if(NOT ARG_LABEL)
    message(FATAL_ERROR "skillsynth_add_gtest(${name}): LABEL is required")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${SKILLSYNTH_TEST_TIMEOUT_SCALE}")
  add_executable(${name} ${ARG_SOURCES})
  # The source and build directories: skillsynth_test_environment
  # (tests/support/test_dirs.hpp), not a definition on every source.
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} skillsynth_test_environment GTest::gtest
                                        GTest::gmock GTest::gtest_main)
  skillsynth_target(${name})
  set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_TESTS_${ARG_LABEL} ${name})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} ${_serial}
    DISCOVERY_TIMEOUT 60)
endfunction()

# SKILLSYNTH_TESTS_BUILD_CLI (default ON): the process tests depend on the
# host program `skillsynth` they spawn. The ThreadSanitizer checker turns it
# off and points SKILLSYNTH_TEST_CLI (environment, read by the DDS fixture) at
# the ci build's program: TSan is about the RT process and the threaded
# libraries (their own unit tests cover host/dds, teleop and the console), and
# compiling the whole host CLI (learning, physics, kinematics) a third time
# cost more than the rest of the TSan build.
option(SKILLSYNTH_TESTS_BUILD_CLI "process tests build the skillsynth host program they spawn" ON)

# skillsynth_test_spawns(<test> <program>...)
# The test runs these programs as processes: build them first (the host
# program `skillsynth` only with SKILLSYNTH_TESTS_BUILD_CLI).
function(skillsynth_test_spawns name)
  foreach(program ${ARGN})
    if(program STREQUAL "skillsynth" AND NOT SKILLSYNTH_TESTS_BUILD_CLI)
      continue()
    endif()
    if(TARGET ${program})
      add_dependencies(${name} ${program})
    endif()
  endforeach()
endfunction()

# skillsynth_add_benchmark(<name> SOURCES <src...> LIBS <lib...>)
# A Google Benchmark program under tests/perf. ctest runs it once, briefly,
# under the label `perf` so it cannot rot; the figures come from running it by
# hand (see README), never from an assertion.
function(skillsynth_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  skillsynth_target(${name})
  add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.001
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name}.smoke PROPERTIES LABELS perf TIMEOUT 300)
endfunction()

# skillsynth_label_targets(<label>...)
# A target `skillsynth_tests_<label>` per label that builds exactly the test
# executables of that label (and, through their dependencies, the programs
# they run), so a sanitizer build compiles only what its labels need. Call
# after every tier's add_subdirectory.
function(skillsynth_label_targets)
  foreach(label ${ARGN})
    get_property(tests GLOBAL PROPERTY SKILLSYNTH_TESTS_${label})
    add_custom_target(skillsynth_tests_${label})
    if(tests)
      add_dependencies(skillsynth_tests_${label} ${tests})
    endif()
  endforeach()
endfunction()
