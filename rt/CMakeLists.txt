# skillsynth_rt_core: mailboxes, interpolation, PD, supervisor, loop.
add_library(skillsynth_rt_core INTERFACE)
target_include_directories(skillsynth_rt_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skillsynth_rt_core INTERFACE skillsynth_hal Threads::Threads)
