# Closed loop through the DAQ driver on fake boards driving the bench plant
# (about 2 s).
skillsynth_add_gtest(daq_bench_test LABEL bench THREADS
  SOURCES daq_closed_loop_test.cpp
  LIBS skillsynth_daq_fake skillsynth_rt_loop skillsynth_hal_mock)
