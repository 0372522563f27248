# Test tiers (ctest labels): unit, bench (closed loop on HAL mocks), integration
# (real processes over DDS, CAN), rtvm (inside the PREEMPT_RT VM), deploy (the .deb
# packages in a fresh Debian 12 root), fuzz (libFuzzer,
# bounded runs; only with SKILLSYNTH_FUZZ), perf (benchmarks, built, not run),
# lint (clang-format over the sources).
if(SKILLSYNTH_FUZZ)
  # The clang fuzz build compiles the fuzzers and the libraries they link, nothing else.
  add_subdirectory(fuzz)
  return()
endif()
# A cross build (or one without the host tools) has the unit tier only: the
# others run programs as child processes, on this machine's architecture.
set(_tiers unit bench integration rtvm deploy browser)
if(CMAKE_CROSSCOMPILING OR NOT SKILLSYNTH_BUILD_HOST)
  set(_tiers unit)
endif()
foreach(tier ${_tiers})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/CMakeLists.txt)
    add_subdirectory(${tier})
  endif()
endforeach()
if(SKILLSYNTH_BUILD_PERF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perf/CMakeLists.txt)
  add_subdirectory(perf)
endif()
skillsynth_label_targets(unit bench integration rtvm threads)
# lint: the sources as clang-format writes them (the project's .clang-format).
find_program(SKILLSYNTH_CLANG_FORMAT NAMES clang-format clang-format-14)
if(SKILLSYNTH_CLANG_FORMAT AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME lint.clang_format
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCLANG_FORMAT=${SKILLSYNTH_CLANG_FORMAT} -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
  set_tests_properties(lint.clang_format PROPERTIES LABELS lint)
endif()
