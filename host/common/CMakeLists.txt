# skillsynth_host_common: input errors, atomic output files, the recording CSV format.
add_library(skillsynth_host_common STATIC
  src/atomic_file.cpp
  src/grid_resampler.cpp
  src/recording.cpp
  src/streaming_file.cpp
)
target_include_directories(skillsynth_host_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_common PUBLIC Eigen3::Eigen)
skillsynth_target(skillsynth_host_common)
