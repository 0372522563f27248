skillsynth_add_gtest(test_host_physics LABEL unit
  SOURCES swap_detector_test.cpp physics_model_test.cpp mujoco_hardware_test.cpp keyframe_tape_test.cpp
  LIBS skillsynth_host_physics mujoco::mujoco)
