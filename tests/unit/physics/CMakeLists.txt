skillsynth_add_gtest(test_host_physics LABEL unit
  SOURCES swap_detector_test.cpp physics_model_test.cpp mujoco_hardware_test.cpp keyframe_tape_test.cpp
    suite_search_test.cpp timestep_check_test.cpp speed_curriculum_test.cpp
    swap_streak_test.cpp start_protocol_test.cpp improved_preparation_test.cpp
    swap_improve_no_kicks_test.cpp suite_description_test.cpp playback_lead_in_test.cpp
  LIBS skillsynth_host_physics mujoco::mujoco)
# The tape the step check and the demo play (config/tapes/).
target_compile_definitions(test_host_physics PRIVATE SKILLSYNTH_SWAP_TAPE="swap_robust.csv")

# swap-bench's, swap-improve's and swap-search's plans and reports, as the
# commands run them.
skillsynth_add_gtest(test_physics_cli_parts LABEL unit
  SOURCES swap_bench_report_test.cpp swap_improve_report_test.cpp swap_search_report_test.cpp
  LIBS skillsynth_cli_physics_parts)
