#pragma once
// What the CAN backends know about each drive after a cycle, so a fault names
// the drive and says what happened.

#include <cstdint>
#include <string>

#include "skillsynth/can/cia402.hpp"

namespace skillsynth::can {

enum class DriveFault : std::uint8_t {
  kNone = 0,
  kFeedbackTimeout,  ///< TPDO / feedback frame missing for feedback_timeout_cycles
  kEmergency,        ///< the drive sent an EMCY with a non-zero error code
  kDriveFault,       ///< the statusword reports FAULT (REACTION ACTIVE)
  kLeftOperational,  ///< the drive's heartbeat reports an NMT state other than operational
  kBusOff,           ///< the drive's bus went bus-off
  kSendFailed,       ///< the cycle's frames could not be queued
};

[[nodiscard]] const char* toString(DriveFault fault) noexcept;

struct DriveStatus {
  std::uint8_t node_id = 0;
  cia402::DriveState state = cia402::DriveState::kUnknown;
  std::uint16_t statusword = 0;
  std::uint32_t missing_cycles = 0;      ///< consecutive cycles without feedback
  std::uint16_t emcy_code = 0;           ///< last EMCY error code
  DriveFault fault = DriveFault::kNone;  ///< first fault, latched until start()
};

/// "elbow (node 3): feedback timeout, state OPERATION ENABLED" — non-RT.
[[nodiscard]] std::string describe(const std::string& actuator, const DriveStatus& status);

}  // namespace skillsynth::can
