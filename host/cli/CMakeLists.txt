# `skillsynth`: every *_command.cpp in this folder registers one subcommand
# (see command_registry.hpp), so subcommands land without editing a list.
file(GLOB SKILLSYNTH_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
# The commands' parts that unit tests call directly (learn's options, inputs,
# transfer and report; play's tape and column plan; segment's options and
# report; record's clock and output; embody's options and report), a library of
# their own so the tests link the code the program runs; they take no CLI11 and
# no DDS.
add_library(skillsynth_cli_parts STATIC learn_options.cpp learn_inputs.cpp learn_transfer.cpp
            learn_report.cpp play_tape.cpp play_column_plan.cpp segment_options.cpp
            segment_report.cpp record_clock.cpp record_output.cpp embody_options.cpp
            embody_report.cpp)
target_include_directories(skillsynth_cli_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skillsynth_cli_parts PUBLIC skillsynth_host_learn skillsynth_host_common
                      skillsynth_hal nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_cli_parts)
# The physics commands' parts the unit tests call (swap-bench's,
# swap-improve's and swap-search's plans and reports), apart from
# skillsynth_cli_parts because they need the physics bench.
if(TARGET skillsynth_host_physics)
  add_library(skillsynth_cli_physics_parts STATIC swap_bench_plan.cpp swap_bench_report.cpp
              swap_improve_plan.cpp swap_improve_report.cpp swap_search_plan.cpp swap_search_report.cpp)
  target_include_directories(skillsynth_cli_physics_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(skillsynth_cli_physics_parts PUBLIC skillsynth_host_physics
                        skillsynth_host_traj skillsynth_host_common nlohmann_json::nlohmann_json)
  skillsynth_target(skillsynth_cli_physics_parts)
endif()
add_executable(skillsynth main.cpp command_registry.cpp marker_options.cpp domain_options.cpp calibrate_capture.cpp calibrate_robot_stream.cpp play_session.cpp ${SKILLSYNTH_COMMAND_SOURCES})
target_include_directories(skillsynth PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skillsynth PRIVATE skillsynth_cli_parts CLI11::CLI11 nlohmann_json::nlohmann_json)
# The host libraries the commands use; an area that has not landed yet is skipped.
foreach(lib skillsynth_host_common skillsynth_host_calib skillsynth_host_kinematics
            skillsynth_host_traj skillsynth_host_learn skillsynth_host_dds skillsynth_host_physics
            skillsynth_host_teleop skillsynth_host_console)
  if(TARGET ${lib})
    target_link_libraries(skillsynth PRIVATE ${lib})
  endif()
endforeach()
if(TARGET skillsynth_cli_physics_parts)
  target_link_libraries(skillsynth PRIVATE skillsynth_cli_physics_parts)
endif()
skillsynth_target(skillsynth)
install(TARGETS skillsynth RUNTIME DESTINATION bin COMPONENT host)
