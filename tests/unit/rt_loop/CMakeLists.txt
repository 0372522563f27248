# Unit tests of the RT loop's own pieces (rt/loop): latency statistics, the
# cyclictest writer, tracking error, the built-in reference, the set-up steps.
skillsynth_add_gtest(rt_loop_test LABEL unit
  SOURCES latency_histogram_test.cpp cyclictest_format_test.cpp tracking_error_test.cpp
          reference_source_test.cpp rt_setup_test.cpp
  LIBS skillsynth_rt_loop)
