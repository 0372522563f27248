skillsynth_add_gtest(console_unit_tests LABEL unit THREADS
  SOURCES console_logic_test.cpp tape_session_test.cpp
  LIBS skillsynth_host_console)
