# skillsynth_can_sim: CiA 402 drives emulated on the hal/mock plant, speaking
# the real wire format over any CanBus; skillsynth-drive-sim runs it on
# SocketCAN interfaces.
add_library(skillsynth_can_sim STATIC src/drive_emulator.cpp src/emulator_object_dictionary.cpp
  src/packed_hand_emulator.cpp src/virtual_can_rig.cpp src/fault_schedule.cpp)
target_include_directories(skillsynth_can_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_can_sim PUBLIC skillsynth_can skillsynth_hal_mock)
skillsynth_target(skillsynth_can_sim)

add_executable(skillsynth-drive-sim src/drive_sim_main.cpp)
target_link_libraries(skillsynth-drive-sim PRIVATE skillsynth_can_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth-drive-sim)
install(TARGETS skillsynth-drive-sim RUNTIME DESTINATION bin COMPONENT host)
