# skillsynth_host_learn: the learning-from-demonstration half of the BesMan
# pipeline (issue 15): CMA-ES, DTW, DMP, embodiment mapping; the first half
# (issue 14): demonstrations from mocap, vMCI and speed-minima segmentation.
add_library(skillsynth_host_learn STATIC
  src/capsule_model.cpp
  src/cartesian_dmp.cpp
  src/change_point_score.cpp
  src/cma_es.cpp
  src/demonstration.cpp
  src/demonstration_segmentation.cpp
  src/dmp.cpp
  src/dtw.cpp
  src/embodiment.cpp
  src/embodiment_map.cpp
  src/embodiment_plot.cpp
  src/embodiment_target.cpp
  src/manual_segmentation.cpp
  src/marker_frame.cpp
  src/hand_pose_trajectory.cpp
  src/nearest_neighbour.cpp
  src/segment_evidence.cpp
  src/segment_features.cpp
  src/segmentation_plot.cpp
  src/speed_minima.cpp
  src/test_functions.cpp
  src/vmci.cpp
  src/vmci_preprocessing.cpp
)
target_include_directories(skillsynth_host_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_learn PUBLIC skillsynth_host_common skillsynth_host_kinematics
                      Eigen3::Eigen PRIVATE skillsynth_hal nlohmann_json::nlohmann_json yaml-cpp)
skillsynth_target(skillsynth_host_learn)
