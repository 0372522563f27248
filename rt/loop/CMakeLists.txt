# skillsynth_rt_loop: RT set-up, the cyclic executive, latency statistics, the
# built-in test reference and the run report.
add_library(skillsynth_rt_loop STATIC
  src/cyclic_executive.cpp
  src/cyclictest_format.cpp
  src/reference_source.cpp
  src/rt_setup.cpp
  src/run_report.cpp
)
target_include_directories(skillsynth_rt_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_rt_loop
  PUBLIC skillsynth_rt_core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_rt_loop)
