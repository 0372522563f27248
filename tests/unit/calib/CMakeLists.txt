skillsynth_add_gtest(calib_unit_tests LABEL unit
  SOURCES point_fit_test.cpp hand_frame_test.cpp calibration_file_test.cpp
  LIBS skillsynth_host_calib)
