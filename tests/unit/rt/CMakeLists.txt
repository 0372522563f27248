skillsynth_add_gtest(rt_setpoint_validator_test LABEL unit THREADS
  SOURCES setpoint_validator_test.cpp
  LIBS skillsynth_rt_core)

# The controller's small pieces, each on its own.
skillsynth_add_gtest(rt_control_pieces_test LABEL unit THREADS
  SOURCES velocity_filter_test.cpp pd_controller_test.cpp setpoint_interpolator_test.cpp
          enable_ramp_test.cpp safety_supervisor_test.cpp fault_monitor_test.cpp
  LIBS skillsynth_rt_core)

# The Controller as a whole, cycle by cycle on a simulated clock.
skillsynth_add_gtest(rt_controller_test LABEL unit THREADS
  SOURCES controller_test.cpp
  LIBS skillsynth_rt_core)

# Mailboxes: semantics, and two threads hammering each (run it under the tsan
# preset too: cmake --preset tsan -B build/<name>-tsan).
skillsynth_add_gtest(rt_mailbox_stress_test LABEL unit THREADS
  SOURCES mailbox_test.cpp mailbox_stress_test.cpp
  LIBS skillsynth_rt_core)

# No allocation after construction (operator new/delete counted around the cycles).
skillsynth_add_gtest(rt_controller_alloc_test LABEL unit THREADS
  SOURCES controller_alloc_test.cpp
  LIBS skillsynth_rt_core)

# The controller at its edges (issue 8): stalls, current and I2t, reference
# limits, stamps, per-actuator HAL status, lost position, NaN checks.
skillsynth_add_gtest(rt_safety_edges_test LABEL unit THREADS
  SOURCES safety_edges_test.cpp
  LIBS skillsynth_rt_core)

# Referencing without motion (issue 20): trusted counters, stored offsets of
# absolute joints and their plausibility window.
skillsynth_add_gtest(rt_referencing_test LABEL unit THREADS
  SOURCES referencing_test.cpp
  LIBS skillsynth_rt_core)
