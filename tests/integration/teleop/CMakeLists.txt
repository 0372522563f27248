# `skillsynth teleop` fed by `skillsynth mocap-replay` over UDP, driving the
# real skillsynth-rt --hal mock over loopback DDS (issue 17).
skillsynth_add_gtest(teleop_integration_test LABEL integration THREADS TIMEOUT 120
  SOURCES teleop_integration_test.cpp
  LIBS skillsynth_host_dds skillsynth_host_common skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(teleop_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../dds)
skillsynth_test_spawns(teleop_integration_test skillsynth-rt skillsynth)

# `calibrate --capture --auto` against `mocap-operator` (a synthetic operator
# mimicking the commanded postures with a known map), commanding the real
# skillsynth-rt --hal mock; the held-out error of the fitted map, and the
# failures (never still, occluded, no stream, bad fit, bad input).
skillsynth_add_gtest(calibrate_capture_test LABEL integration THREADS TIMEOUT 120
  SOURCES calibrate_capture_test.cpp
  LIBS skillsynth_host_dds skillsynth_host_common skillsynth_host_teleop skillsynth_host_calib
       skillsynth_host_kinematics skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(calibrate_capture_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../dds)
skillsynth_test_spawns(calibrate_capture_test skillsynth-rt skillsynth)
