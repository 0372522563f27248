# skillsynth-rt --check-box (rt/boxcheck): CPU lists and the system files, the
# checks on a fake /proc, /sys, /etc, /dev tree, and the kernel check on this
# machine; the command itself (box_command_test) when skillsynth-rt is built.
skillsynth_add_gtest(rt_boxcheck_test LABEL unit
  SOURCES cpu_list_test.cpp box_check_test.cpp
  LIBS skillsynth_rt_boxcheck skillsynth_rt_loop nlohmann_json::nlohmann_json)

# Not in a cross build: the test runs the program as a child, which the
# emulator (CMAKE_CROSSCOMPILING_EMULATOR) does not reach.
if(TARGET skillsynth-rt AND NOT CMAKE_CROSSCOMPILING)
  skillsynth_add_gtest(rt_box_command_test LABEL unit
    SOURCES box_command_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  add_dependencies(rt_box_command_test skillsynth-rt)
endif()
