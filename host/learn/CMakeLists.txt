# skillsynth_host_learn: the learning-from-demonstration half of the BesMan
# pipeline (issue 15): CMA-ES, DTW, DMP, embodiment mapping.
add_library(skillsynth_host_learn STATIC
  src/cma_es.cpp
  src/dmp.cpp
  src/dtw.cpp
  src/test_functions.cpp
)
target_include_directories(skillsynth_host_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_learn PUBLIC skillsynth_host_common Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_host_learn)
