# skillsynth_hal_mock: the bench plant (DC motor, gear, friction, hard stops),
# its encoders and A/D converters, and fault injection, behind HardwareInterface.
add_library(skillsynth_hal_mock STATIC
  src/actuator_plant.cpp
  src/fault_injector.cpp
  src/gaussian_noise.cpp
  src/mock_hardware.cpp
  src/plant_params.cpp
)
target_include_directories(skillsynth_hal_mock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_hal_mock PUBLIC skillsynth_hal)
skillsynth_target(skillsynth_hal_mock)
