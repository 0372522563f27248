skillsynth_add_gtest(rt_setpoint_validator_test LABEL unit
  SOURCES setpoint_validator_test.cpp
  LIBS skillsynth_rt_core)
