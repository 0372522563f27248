# skillsynth_hal: joint types, conversions, robot configuration.
# (Sources are added as they land; header-only until then.)
add_library(skillsynth_hal INTERFACE)
target_include_directories(skillsynth_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# mock/: the bench plant with fault injection (skillsynth_hal_mock).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mock/CMakeLists.txt)
  add_subdirectory(mock)
endif()
