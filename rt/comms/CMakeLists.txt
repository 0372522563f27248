# skillsynth_rt_comms: the non-RT DDS comms thread of skillsynth-rt.
add_library(skillsynth_rt_comms STATIC
  src/dds_comms.cpp
  src/dds_comms_commands.cpp
  src/dds_comms_setpoints.cpp
  src/dds_comms_status.cpp
  src/ingress_gate.cpp
  src/receive_threads.cpp
  src/wire.cpp
  src/writer_table.cpp
)
target_include_directories(skillsynth_rt_comms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_rt_comms PUBLIC skillsynth_rt_core PRIVATE skillsynth_proto skillsynth_proto_security Threads::Threads)
skillsynth_target(skillsynth_rt_comms)
