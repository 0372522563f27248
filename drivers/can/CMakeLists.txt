# skillsynth_can: the CanBus interface with its SocketCAN and virtual
# backends, the CANopen (CiA 301/402) and packed-frame codecs, bus load, the
# `can:` section of a robot description, and the HardwareInterface backends.
add_library(skillsynth_can STATIC
  src/bus_error.cpp
  src/can_backend.cpp
  src/bus_load.cpp
  src/can_bus.cpp
  src/bus_load_report.cpp
  src/can_config_loader.cpp
  src/cia301.cpp
  src/cia402.cpp
  src/cia402_hardware.cpp
  src/drive_status.cpp
  src/packed_frames.cpp
  src/packed_hand_hardware.cpp
  src/pdo_codec.cpp
  src/socketcan/socketcan_bus.cpp
  src/virtual/virtual_can_network.cpp
)
target_include_directories(skillsynth_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The loader reuses the HAL's private file and YAML document readers (hal/src/yaml_fields.hpp).
target_include_directories(skillsynth_can PRIVATE ${PROJECT_SOURCE_DIR}/hal/src)
target_link_libraries(skillsynth_can PUBLIC skillsynth_hal PRIVATE yaml-cpp)
skillsynth_target(skillsynth_can)

# sim/: the CiA 402 drive emulator on the hal/mock plant, and skillsynth-drive-sim.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
