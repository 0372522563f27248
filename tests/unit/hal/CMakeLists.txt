skillsynth_add_gtest(hal_conversions_test LABEL unit
  SOURCES conversions_test.cpp
  LIBS skillsynth_hal)

skillsynth_add_gtest(hal_config_test LABEL unit
  SOURCES config_test.cpp
  LIBS skillsynth_hal)

skillsynth_add_gtest(base_atomic_file_test LABEL unit
  SOURCES atomic_file_test.cpp
  LIBS skillsynth_base)

skillsynth_add_gtest(hal_stored_offsets_test LABEL unit
  SOURCES stored_offsets_test.cpp
  LIBS skillsynth_hal)
