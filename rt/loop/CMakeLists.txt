# skillsynth_rt_loop: RT set-up, the cyclic executive, latency statistics, the
# built-in test reference and the run report (rt/include/skillsynth/rt/).
add_library(skillsynth_rt_loop STATIC
  atomic_file.cpp
  cyclic_executive.cpp
  cyclictest_format.cpp
  reference_source.cpp
  rt_setup.cpp
  run_report.cpp
)
target_link_libraries(skillsynth_rt_loop
  PUBLIC skillsynth_rt_core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_rt_loop)
