# skillsynth_base: the lowest layer, below hal, rt and host alike: the
# monotonic clock, the atomic file writer, raw device code ranges.
add_library(skillsynth_base STATIC
  src/atomic_file.cpp
)
target_include_directories(skillsynth_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
skillsynth_target(skillsynth_base)
