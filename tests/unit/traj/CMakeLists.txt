skillsynth_add_gtest(test_host_traj LABEL unit
  SOURCES gaussian_fit_test.cpp crop_kicks_test.cpp prepare_test.cpp prepare_recording_test.cpp
          synth_demo_test.cpp tape_chain_test.cpp csv_figure_test.cpp
  LIBS skillsynth_host_traj)

# End to end through the built program: synth-demo | prepare.
skillsynth_add_gtest(test_host_traj_cli LABEL unit
  SOURCES cli_test.cpp
  LIBS skillsynth_host_common nlohmann_json::nlohmann_json)
add_dependencies(test_host_traj_cli skillsynth)
