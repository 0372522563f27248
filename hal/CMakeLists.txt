# skillsynth_hal: joint types, conversions, robot configuration.
add_library(skillsynth_hal STATIC
  src/conversions.cpp
)
target_include_directories(skillsynth_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
skillsynth_target(skillsynth_hal)

# mock/: the bench plant with fault injection (skillsynth_hal_mock).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mock/CMakeLists.txt)
  add_subdirectory(mock)
endif()
