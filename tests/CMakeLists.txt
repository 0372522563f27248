# Test tiers (ctest labels): unit, bench (closed loop on HAL mocks), integration
# (real processes over DDS, CAN), rtvm (inside the PREEMPT_RT VM), perf (benchmarks, built, not run).
foreach(tier unit bench integration rtvm fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/CMakeLists.txt)
    add_subdirectory(${tier})
  endif()
endforeach()
if(SKILLSYNTH_BUILD_PERF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perf/CMakeLists.txt)
  add_subdirectory(perf)
endif()
