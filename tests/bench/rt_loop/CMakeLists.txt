# Bench tests: closed loop on the mock plant through the free-running executive.
skillsynth_add_gtest(rt_bench_test LABEL bench
  SOURCES step_response_test.cpp sine_tracking_test.cpp watchdog_test.cpp fault_test.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock)
