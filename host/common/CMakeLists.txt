# skillsynth_host_common: input errors, the recording CSV format, Qualisys TSV (atomic output files: skillsynth_base).
add_library(skillsynth_host_common STATIC
  src/gnuplot_png.cpp
  src/grid_resampler.cpp
  src/mocap_tsv.cpp
  src/recording.cpp
  src/streaming_file.cpp
)
target_include_directories(skillsynth_host_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_common PUBLIC skillsynth_base Eigen3::Eigen)
skillsynth_target(skillsynth_host_common)
