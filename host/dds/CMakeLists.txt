# skillsynth_host_dds: participant, topic, reader and writer wrappers and the
# controller client (commands with acknowledgement) for the host tools.
add_library(skillsynth_host_dds STATIC
  src/controller_client.cpp
  src/domain.cpp
  src/endpoints.cpp
  src/interrupt.cpp
  src/state_csv.cpp
  src/state_stats.cpp
  src/homing_watch.cpp
  src/status_text.cpp
  src/stream_watch.cpp
  src/teleop_status.cpp
)
target_include_directories(skillsynth_host_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_host_dds PUBLIC skillsynth_proto skillsynth_proto_security skillsynth_hal nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_host_dds)
