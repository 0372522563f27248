skillsynth_add_gtest(teleop_unit_tests LABEL unit THREADS
  SOURCES marker_packet_test.cpp teleop_mapper_test.cpp tape_recorder_test.cpp fingertip_csv_test.cpp
          stillness_detector_test.cpp capture_pairs_test.cpp synthetic_operator_test.cpp
  LIBS skillsynth_host_teleop skillsynth_host_calib skillsynth_host_kinematics skillsynth_hal skillsynth_base)
