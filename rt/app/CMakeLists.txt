# skillsynth-rt: the RT process (see rt/app/main.cpp): its options in rt_arguments.cpp, the run
# in run_command.cpp (what it reads first in run_inputs.cpp) over the --hal chosen in
# hal_backend.cpp, --check-config and --check-box in their *_command.cpp.
add_executable(skillsynth-rt main.cpp rt_arguments.cpp run_inputs.cpp run_command.cpp hal_backend.cpp
  stop_signals.cpp check_config_command.cpp box_command.cpp)
target_link_libraries(skillsynth-rt PRIVATE skillsynth_rt_loop skillsynth_rt_comms skillsynth_proto_security skillsynth_hal_mock
  skillsynth_can_sim skillsynth_daq_comedi skillsynth_rt_boxcheck CLI11::CLI11 nlohmann_json::nlohmann_json)
# --hal mujoco (the physics bench) when MuJoCo is built (not in the arm64 cross build).
if(SKILLSYNTH_WITH_MUJOCO)
  target_link_libraries(skillsynth-rt PRIVATE skillsynth_hal_mujoco)
endif()
target_compile_definitions(skillsynth-rt PRIVATE SKILLSYNTH_WITH_MUJOCO=$<BOOL:${SKILLSYNTH_WITH_MUJOCO}>)
skillsynth_target(skillsynth-rt)
install(TARGETS skillsynth-rt RUNTIME DESTINATION bin COMPONENT rt)
