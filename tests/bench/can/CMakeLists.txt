# Closed loop over the CAN backends on the virtual bus: the controller and
# executive of skillsynth-rt, Cia402Hardware / PackedHandHardware, and the
# emulated drives on the bench plant. About 10 s on the 2-core machine.
skillsynth_add_gtest(can_bench_test LABEL bench THREADS
  SOURCES closed_loop_test.cpp fault_test.cpp startup_test.cpp drive_homing_test.cpp
  LIBS skillsynth_can_sim skillsynth_rt_loop)

# skillsynth-rt --hal can and skillsynth-drive-sim as processes (about 3 s).
skillsynth_add_gtest(can_cli_test LABEL bench THREADS
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(can_cli_test skillsynth-rt skillsynth-drive-sim)
