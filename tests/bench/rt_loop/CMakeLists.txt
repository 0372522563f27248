# Bench tests: closed loop on the mock plant through the free-running executive.
skillsynth_add_gtest(rt_bench_test LABEL bench THREADS
  SOURCES step_response_test.cpp sine_tracking_test.cpp watchdog_test.cpp fault_test.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock)

# The fault matrix of docs/safety.md: every fault into a running loop, its
# bound, the measured reaction, the outputs after (prints the table; ~20 s).
skillsynth_add_gtest(rt_fault_matrix_test LABEL bench THREADS
  SOURCES fault_matrix_test.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock
  TIMEOUT 300)

# skillsynth-rt as a process on the mock (report, histogram, exit codes).
skillsynth_add_gtest(rt_cli_test LABEL bench THREADS
  SOURCES skillsynth_rt_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(rt_cli_test skillsynth-rt)

# Hard-stop homing on the bench plant: random start offsets, missing stop,
# jammed joint, fault during homing, enable refused while unreferenced.
skillsynth_add_gtest(rt_homing_test LABEL bench THREADS
  SOURCES homing_test.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock)
