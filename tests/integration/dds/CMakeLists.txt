# DDS integration tests: skillsynth-rt and skillsynth as real processes over
# loopback DDS (config/dds/loopback.xml), one domain id per test.
skillsynth_add_gtest(dds_integration_test LABEL integration THREADS TIMEOUT 120
  SOURCES dds_integration_test.cpp stream_owner_test.cpp home_integration_test.cpp
          receive_priority_test.cpp
  LIBS skillsynth_host_dds skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(dds_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The flood test loads both cores on purpose: alone, so it cannot make the
# other tests' watchdogs and timings fail (same source, its one test only).
skillsynth_add_gtest(dds_flood_test LABEL integration THREADS TIMEOUT 120 SERIAL
  SOURCES stream_owner_test.cpp
  LIBS skillsynth_host_dds skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(dds_flood_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dds_flood_test PRIVATE SKILLSYNTH_DDS_FLOOD_TEST=1)
# The tests spawn these binaries.
skillsynth_test_spawns(dds_integration_test skillsynth-rt skillsynth)
skillsynth_test_spawns(dds_flood_test skillsynth-rt skillsynth)

# `skillsynth play` against skillsynth-rt (issue 9): refusals, --hold-missing, stops.
skillsynth_add_gtest(play_integration_test LABEL integration THREADS TIMEOUT 180
  SOURCES play_integration_test.cpp
  LIBS skillsynth_host_dds skillsynth_host_common skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(play_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
skillsynth_test_spawns(play_integration_test skillsynth-rt skillsynth)

# DDS Security (issue 18): a test PKI made by toolchain/security/make-pki into
# a temporary directory, the controller with --security, attackers as
# dds_secure_peer and skillsynth processes.
add_executable(dds_secure_peer secure_peer.cpp)
target_link_libraries(dds_secure_peer PRIVATE skillsynth_host_dds nlohmann_json::nlohmann_json)
skillsynth_target(dds_secure_peer)
skillsynth_add_gtest(dds_security_test LABEL integration THREADS TIMEOUT 300
  SOURCES security_test.cpp
  LIBS skillsynth_host_dds skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(dds_security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
skillsynth_test_spawns(dds_security_test dds_secure_peer skillsynth-rt skillsynth)
# The secure flood (100 000 setpoints/s from a host without certificate and
# from a permitted non-owner) loads both cores: alone, like dds_flood_test.
skillsynth_add_gtest(dds_security_flood_test LABEL integration THREADS TIMEOUT 180 SERIAL
  SOURCES security_test.cpp
  LIBS skillsynth_host_dds skillsynth_hal nlohmann_json::nlohmann_json)
target_include_directories(dds_security_flood_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dds_security_flood_test PRIVATE SKILLSYNTH_DDS_SECURITY_FLOOD_TEST=1)
skillsynth_test_spawns(dds_security_flood_test dds_secure_peer skillsynth-rt skillsynth)
