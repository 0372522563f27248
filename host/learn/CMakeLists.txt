# skillsynth_host_learn: the learning-from-demonstration half of the BesMan
# pipeline (issue 15): CMA-ES, DTW, DMP, embodiment mapping.
add_library(skillsynth_host_learn STATIC
  src/capsule_model.cpp
  src/cma_es.cpp
  src/dmp.cpp
  src/dtw.cpp
  src/embodiment.cpp
  src/embodiment_map.cpp
  src/embodiment_target.cpp
  src/mocap_tsv.cpp
  src/test_functions.cpp
)
target_include_directories(skillsynth_host_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_learn PUBLIC skillsynth_host_common skillsynth_host_kinematics
                      Eigen3::Eigen PRIVATE skillsynth_hal nlohmann_json::nlohmann_json yaml-cpp)
skillsynth_target(skillsynth_host_learn)
