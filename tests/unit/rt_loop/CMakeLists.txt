# Unit tests of the RT loop's own pieces (rt/loop): latency statistics, the
# cyclictest writer, tracking error, the built-in reference, the set-up steps.
skillsynth_add_gtest(rt_loop_test LABEL unit THREADS
  SOURCES latency_histogram_test.cpp cyclictest_format_test.cpp tracking_error_test.cpp
          reference_source_test.cpp rt_setup_test.cpp
  LIBS skillsynth_rt_loop)

skillsynth_add_gtest(rt_executive_test LABEL unit THREADS
  SOURCES cyclic_executive_test.cpp executive_exit_test.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock)

# Fixed memory, proven (issue 2): interposed allocator + RUSAGE_THREAD faults
# over 100 000 cycles, and over the CAN backends on the virtual bus (50 000
# cycles each). Not under sanitizers: they interpose malloc themselves.
if(NOT SKILLSYNTH_SANITIZE)
  skillsynth_add_gtest(rt_zero_alloc_test LABEL unit THREADS
    SOURCES zero_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS skillsynth_rt_loop skillsynth_hal_mock skillsynth_can_sim)
  target_include_directories(rt_zero_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
