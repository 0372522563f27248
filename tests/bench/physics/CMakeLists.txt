# The physics bench end to end: skillsynth-rt --hal mujoco and the swap-bench
# / swap-search commands as processes (a few seconds of simulated time each).
skillsynth_add_gtest(physics_cli_test LABEL bench
  SOURCES physics_cli_test.cpp
  LIBS skillsynth_host_common nlohmann_json::nlohmann_json
  TIMEOUT 300)
add_dependencies(physics_cli_test skillsynth skillsynth-rt)
target_compile_definitions(physics_cli_test PRIVATE SKILLSYNTH_SWAP_TAPE="swap_placed.csv")
