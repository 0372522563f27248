skillsynth_add_gtest(hal_conversions_test LABEL unit
  SOURCES conversions_test.cpp
  LIBS skillsynth_hal)
