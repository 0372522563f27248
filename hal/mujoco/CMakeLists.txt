# skillsynth_hal_mujoco: the physics bench's simulated hand and balls (MuJoCo
# 2.2.2 from Debian, libmujoco-dev) behind HardwareInterface, beside the
# bench plant of hal/mock. Only what runs the bench links it.
add_library(skillsynth_hal_mujoco STATIC
  src/mujoco_hardware.cpp
  src/mujoco_scene.cpp
)
target_include_directories(skillsynth_hal_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The motor model (plantParamsFromConfig) is the bench plant's: one DC-motor
# description for both benches.
target_link_libraries(skillsynth_hal_mujoco PUBLIC skillsynth_hal skillsynth_hal_mock PRIVATE mujoco::mujoco)
skillsynth_target(skillsynth_hal_mujoco)
