# skillsynth_host_teleop: live teleoperation (issue 17): the mocap UDP packet,
# the replay source's take, the marker -> hand frame -> M -> IK map with its
# fault reactions, the tape recorder, and the calibration session's parts
# (postures, stillness, pairs). The DDS sessions are in cli/.
add_library(skillsynth_host_teleop STATIC
  src/calibration_postures.cpp
  src/capture_pairs.cpp
  src/finger_tracker.cpp
  src/fingertip_csv.cpp
  src/hand_fingertips.cpp
  src/marker_packet.cpp
  src/marker_take.cpp
  src/stillness_detector.cpp
  src/synthetic_operator.cpp
  src/synthetic_take.cpp
  src/tape_recorder.cpp
  src/teleop_mapper.cpp
  src/udp_socket.cpp
)
target_include_directories(skillsynth_host_teleop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_teleop PUBLIC skillsynth_host_common skillsynth_host_calib
                      skillsynth_host_kinematics skillsynth_base
                      nlohmann_json::nlohmann_json Eigen3::Eigen
                      PRIVATE yaml-cpp)
skillsynth_target(skillsynth_host_teleop)
