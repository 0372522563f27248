# The comms thread's ingress gate (private to rt/comms: its src/ folder).
get_target_property(_comms_dir skillsynth_rt_comms SOURCE_DIR)
skillsynth_add_gtest(rt_ingress_gate_test LABEL unit THREADS
  SOURCES ingress_gate_test.cpp
  LIBS skillsynth_rt_comms skillsynth_rt_core skillsynth_proto)
target_include_directories(rt_ingress_gate_test PRIVATE ${_comms_dir}/src)

# Cyclone's receive threads at SCHED_FIFO (--dds-receive-priority): one
# participant over loopback on its own domain id.
skillsynth_add_gtest(rt_receive_threads_test LABEL unit THREADS
  SOURCES receive_threads_test.cpp
  LIBS skillsynth_rt_comms skillsynth_proto)
target_include_directories(rt_receive_threads_test PRIVATE ${_comms_dir}/src)

# Which governance protects the setpoint payload on its own (the controller
# warns: Cyclone 0.10.2 may drop a setpoint at the reader hand-over).
skillsynth_add_gtest(proto_governance_test LABEL unit
  SOURCES governance_test.cpp
  LIBS skillsynth_proto_security)
