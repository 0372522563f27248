# skillsynth_host_physics: the physics bench's host side: the MJCF model from
# the robot description, the swap detector, the bench runner and its suite,
# the keyframe tape and its search.
add_library(skillsynth_host_physics STATIC
  src/ball_placement.cpp
  src/bench_run.cpp
  src/hand_mjcf.cpp
  src/improved_preparation.cpp
  src/keyframe_tape.cpp
  src/playback_lead_in.cpp
  src/physics_config.cpp
  src/speed_curriculum.cpp
  src/swap_detector.cpp
  src/swap_improve.cpp
  src/swap_search.cpp
  src/swap_streak.cpp
  src/suite_search.cpp
  src/swap_plot.cpp
  src/swap_suite.cpp
  src/wave_gait.cpp
)
target_include_directories(skillsynth_host_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_physics PUBLIC skillsynth_host_common skillsynth_host_kinematics
  skillsynth_host_traj skillsynth_host_learn skillsynth_hal skillsynth_hal_mujoco
  # the bench runs the RT controller at simulated time (bench_run.hpp says why)
  skillsynth_rt_loop PRIVATE yaml-cpp)
skillsynth_target(skillsynth_host_physics)
