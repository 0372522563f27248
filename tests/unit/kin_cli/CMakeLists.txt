# The `skillsynth ik` and `skillsynth calibrate` commands run as processes: exit
# codes, messages, JSON and files as a user sees them. The binary's path comes
# from the build (not the environment), so the test always runs the one built
# beside it.
find_package(nlohmann_json CONFIG REQUIRED)
skillsynth_add_gtest(kin_cli_tests LABEL unit
  SOURCES kin_cli_test.cpp
  LIBS skillsynth_host_kinematics nlohmann_json::nlohmann_json)
add_dependencies(kin_cli_tests skillsynth)
