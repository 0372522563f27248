# skillsynth_host_traj: trajectory preparation (issue 5) — idle crop, kicks,
# Gaussian smoothing, time-warp speed-up, loop; the synthetic demo recording;
# the gnuplot figure.
add_library(skillsynth_host_traj STATIC
  src/gaussian_fit.cpp
  src/idle_crop.cpp
  src/kicks.cpp
  src/prepare.cpp
  src/prepare_recording.cpp
  src/synth_demo.cpp
  src/trajectory_plot.cpp
  src/uniform_rate.cpp
)
target_include_directories(skillsynth_host_traj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_traj PUBLIC skillsynth_host_common Eigen3::Eigen)
skillsynth_target(skillsynth_host_traj)
