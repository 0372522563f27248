skillsynth_add_gtest(test_host_learn LABEL unit
  SOURCES cartesian_dmp_test.cpp cma_es_test.cpp dmp_test.cpp dtw_test.cpp embodiment_test.cpp mocap_reader_test.cpp
          segmentation_test.cpp classification_test.cpp
  LIBS skillsynth_host_learn)

# End to end through the built program: dtw, dmp fit | rollout.
skillsynth_add_gtest(test_host_learn_cli LABEL unit
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json Eigen3::Eigen)
add_dependencies(test_host_learn_cli skillsynth)

# learn's tally, report and option reading, as `skillsynth learn` runs them;
# segment's and embody's options and reports, as those commands run them.
skillsynth_add_gtest(test_host_learn_report LABEL unit
  SOURCES learn_report_test.cpp segment_report_test.cpp embody_report_test.cpp
  LIBS skillsynth_cli_parts)
