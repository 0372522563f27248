# skillsynth_host_calib: hand frame from markers, the human-to-robot fingertip
# map M (affine H M = G, or rigid/similarity), calibration files and the small
# numeric CSV reader the calibration and IK commands share.
add_library(skillsynth_host_calib STATIC
  src/hand_frame.cpp
  src/point_fit.cpp
  src/numeric_csv.cpp
  src/calibration_file.cpp)
target_include_directories(skillsynth_host_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_calib PUBLIC Eigen3::Eigen skillsynth_host_common
                      PRIVATE yaml-cpp)
skillsynth_target(skillsynth_host_calib)
