# skillsynth_rt_core: mailboxes, interpolation, PD, supervisor, the per-cycle controller.
add_library(skillsynth_rt_core STATIC
  src/controller.cpp
  src/fault_monitor.cpp
  src/homing_sequencer.cpp
  src/safety_supervisor.cpp
  src/setpoint_interpolator.cpp
  src/setpoint_validator.cpp
)
target_include_directories(skillsynth_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_rt_core PUBLIC skillsynth_hal Threads::Threads)
skillsynth_target(skillsynth_rt_core)
