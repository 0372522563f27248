# libFuzzer targets (tests/fuzz/). Built only with SKILLSYNTH_FUZZ=ON and clang
# (the `fuzz` preset); otherwise skillsynth_fuzz_target() does nothing.
#
# skillsynth_fuzz_target(<name> <source>... [LIBS <lib>...] [INCLUDES <dir>...] [SECONDS <s>]
#                        [ARGS <libFuzzer flag>...])
#   One fuzzer executable `fuzz_<name>` linked with -fsanitize=fuzzer,address,undefined,
#   its seed corpus in tests/fuzz/corpus/<name>/, and a ctest entry `fuzz.<name>`
#   (label `fuzz`) that runs it for SECONDS (default SKILLSYNTH_FUZZ_SECONDS) with
#   the ARGS (e.g. -max_len=8192 when inputs may be longer than the seeds).
#   New inputs go to <build>/fuzz/<name>/corpus, crashes to <build>/fuzz/<name>/,
#   so a run never writes into the source tree. SKILLSYNTH_FUZZ_SOURCE_DIR names
#   the source tree in the code (for config files the target loads once).

option(SKILLSYNTH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
set(SKILLSYNTH_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")

if(SKILLSYNTH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SKILLSYNTH_FUZZ needs clang (use the `fuzz` preset)")
  endif()
  # Coverage instrumentation and the checkers for every library the fuzzers
  # link; the fuzzer's main only in the fuzz executables (below). Any UB is a
  # crash, so the fuzzer stops on it instead of printing and going on.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_custom_target(skillsynth_fuzzers)
endif()

function(skillsynth_fuzz_target name)
  if(NOT SKILLSYNTH_FUZZ)
    return()
  endif()
  cmake_parse_arguments(ARG "" "SECONDS" "LIBS;INCLUDES;ARGS" ${ARGN})
  if(NOT ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "skillsynth_fuzz_target(${name}): no sources")
  endif()
  if(NOT ARG_SECONDS)
    set(ARG_SECONDS ${SKILLSYNTH_FUZZ_SECONDS})
  endif()
  set(seeds ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
  if(NOT IS_DIRECTORY ${seeds})
    message(FATAL_ERROR "skillsynth_fuzz_target(${name}): no seed corpus in ${seeds}")
  endif()
  set(exe fuzz_${name})
  add_executable(${exe} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
  target_include_directories(${exe} PRIVATE ${ARG_INCLUDES})
  target_compile_definitions(${exe} PRIVATE SKILLSYNTH_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  skillsynth_target(${exe})
  add_dependencies(skillsynth_fuzzers ${exe})

  set(work ${PROJECT_BINARY_DIR}/fuzz/${name})
  file(MAKE_DIRECTORY ${work}/corpus)
  # -timeout: one input taking a second is a hang worth a report;
  # -rss_limit_mb: well under the machine's memory with two jobs at once.
  add_test(NAME fuzz.${name}
           COMMAND ${exe} -max_total_time=${ARG_SECONDS} -timeout=5 -rss_limit_mb=1024
                   -print_final_stats=1 ${ARG_ARGS} -artifact_prefix=${work}/ ${work}/corpus
                   ${seeds}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  math(EXPR timeout "${ARG_SECONDS} + 120")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                       ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1")
endfunction()
