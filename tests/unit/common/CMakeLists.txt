skillsynth_add_gtest(test_host_common LABEL unit
  SOURCES recording_test.cpp grid_resampler_test.cpp streaming_file_test.cpp
  LIBS skillsynth_host_common)
