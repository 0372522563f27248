skillsynth_add_gtest(test_host_dds LABEL unit THREADS
  SOURCES stream_watch_test.cpp teleop_status_test.cpp homing_watch_test.cpp state_csv_test.cpp
          status_text_test.cpp
  LIBS skillsynth_host_dds)
# play's tape and column plan, record's clock and output, as `skillsynth play`
# and `skillsynth record` run them, without DDS.
skillsynth_add_gtest(test_play_tape LABEL unit
  SOURCES play_tape_test.cpp record_parts_test.cpp
  LIBS skillsynth_cli_parts)
