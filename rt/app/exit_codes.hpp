#pragma once
// skillsynth-rt's exit status (main.cpp's header says when each is given).

namespace skillsynth::rt::app {

inline constexpr int kExitFailed =
    1;  ///< the run failed: RT refused, a fault, the HAL did not start
inline constexpr int kExitBadInput = 2;  ///< bad usage or bad input: arguments, description, files

}  // namespace skillsynth::rt::app
