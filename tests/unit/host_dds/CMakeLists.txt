skillsynth_add_gtest(test_host_dds LABEL unit THREADS
  SOURCES stream_watch_test.cpp teleop_status_test.cpp homing_watch_test.cpp
  LIBS skillsynth_host_dds)
