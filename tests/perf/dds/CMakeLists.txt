# DDS setpoint-path latency against a running skillsynth-rt: a measurement
# tool, not a Google Benchmark (it needs the controller as a second process).
# scripts/setpoint-latency runs it beside ddsperf ping/pong.
add_executable(setpoint_latency setpoint_latency.cpp)
target_link_libraries(setpoint_latency PRIVATE skillsynth_host_dds)
skillsynth_target(setpoint_latency)

# The setpoint path's ablation (docs/latency.md): two processes of its own
# per variant, ddsperf in the same run. Its types (idl/AblationTypes.idl)
# are generated here; they never reach the robot's wire.
if(TARGET CycloneDDS::idlc AND NOT CMAKE_CROSSCOMPILING)
  set(_idlc CycloneDDS::idlc)
else()
  find_program(SKILLSYNTH_IDLC idlc NO_CMAKE_FIND_ROOT_PATH)
  set(_idlc ${SKILLSYNTH_IDLC})
endif()
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${_gen}/AblationTypes.c ${_gen}/AblationTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${_idlc} -o ${_gen} ${CMAKE_CURRENT_SOURCE_DIR}/idl/AblationTypes.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/AblationTypes.idl
  COMMENT "idlc AblationTypes.idl"
  VERBATIM)
add_library(skillsynth_ablation_types STATIC ${_gen}/AblationTypes.c)
set_target_properties(skillsynth_ablation_types PROPERTIES LINKER_LANGUAGE C)
target_include_directories(skillsynth_ablation_types PUBLIC ${_gen})
target_link_libraries(skillsynth_ablation_types PUBLIC CycloneDDS::ddsc)

add_executable(setpoint_ablation setpoint_ablation.cpp)
# The ingress gate is rt/comms' private part: the ablation times the real one.
target_include_directories(setpoint_ablation PRIVATE ${PROJECT_SOURCE_DIR}/rt/comms/src)
target_link_libraries(setpoint_ablation PRIVATE skillsynth_host_dds skillsynth_rt_comms
                      skillsynth_ablation_types skillsynth_proto skillsynth_test_environment)
skillsynth_target(setpoint_ablation)

# Built, not measured in ctest: --help, and the ablation's two-process path
# for one short variant (about 2 s; no ddsperf, nothing asserted on time).
add_test(NAME setpoint_latency.help COMMAND setpoint_latency --help)
add_test(NAME setpoint_ablation.help COMMAND setpoint_ablation --help)
add_test(NAME setpoint_ablation.smoke
         COMMAND setpoint_ablation --variants ours --count 100 --no-ddsperf
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(setpoint_latency.help setpoint_ablation.help setpoint_ablation.smoke
                     PROPERTIES LABELS perf TIMEOUT 120)
