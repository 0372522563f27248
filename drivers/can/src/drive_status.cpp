#include "skillsynth/can/drive_status.hpp"

#include <cstdio>

namespace skillsynth::can {

const char* toString(DriveFault fault) noexcept {
  switch (fault) {
    case DriveFault::kNone:
      return "ok";
    case DriveFault::kFeedbackTimeout:
      return "feedback timeout";
    case DriveFault::kEmergency:
      return "emergency (EMCY)";
    case DriveFault::kDriveFault:
      return "drive reports FAULT";
    case DriveFault::kLeftOperational:
      return "left NMT operational";
    case DriveFault::kBusOff:
      return "bus-off";
    case DriveFault::kSendFailed:
      return "send failed";
  }
  return "?";
}

std::string describe(const std::string& actuator, const DriveStatus& s) {
  char extra[64] = "";
  if (s.fault == DriveFault::kEmergency) {
    std::snprintf(extra, sizeof(extra), " 0x%04X", s.emcy_code);
  } else if (s.fault == DriveFault::kFeedbackTimeout) {
    std::snprintf(extra, sizeof(extra), " (%u cycles)", s.missing_cycles);
  }
  return actuator + " (node " + std::to_string(s.node_id) + "): " + toString(s.fault) + extra +
         ", state " + std::string(cia402::toString(s.state));
}

}  // namespace skillsynth::can
