skillsynth_add_gtest(test_host_common LABEL unit
  SOURCES recording_test.cpp
  LIBS skillsynth_host_common)
