# skillsynth_host_common: input errors, the recording CSV format.
add_library(skillsynth_host_common INTERFACE)
target_include_directories(skillsynth_host_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
