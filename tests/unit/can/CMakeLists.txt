# drivers/can: codecs with known byte vectors, the CiA 402 state machine from
# every state, bus load against hand computations, the `can:` loader, the
# virtual bus, skillsynth-drive-sim's fault schedule, and the SocketCAN
# backend (skipped, saying why, without AF_CAN).
skillsynth_add_gtest(can_unit_test LABEL unit THREADS
  SOURCES codec_test.cpp cia402_test.cpp bus_load_test.cpp can_config_test.cpp
          virtual_bus_test.cpp fault_schedule_test.cpp
  LIBS skillsynth_can skillsynth_can_sim)

# The real SocketCAN path: runs for real where vcan exists (the RT VM),
# reports SKIPPED with the reason elsewhere.
skillsynth_add_gtest(can_socketcan_test LABEL unit THREADS
  SOURCES socketcan_test.cpp
  LIBS skillsynth_can)
# ... and inside the PREEMPT_RT VM with vcan0 up (rtvm.registered, toolchain/rtvm/README.md).
set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_RTVM_TESTS can_socketcan_test)
