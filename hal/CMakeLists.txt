# skillsynth_hal: joint types, conversions, robot configuration.
# (Sources are added as they land; header-only until then.)
add_library(skillsynth_hal INTERFACE)
target_include_directories(skillsynth_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
