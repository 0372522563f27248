#include "skillsynth/can/can_bus.hpp"

namespace skillsynth::can {

std::string_view toString(CanIoStatus status) noexcept {
  switch (status) {
    case CanIoStatus::kOk:
      return "ok";
    case CanIoStatus::kWouldBlock:
      return "would block";
    case CanIoStatus::kBusOff:
      return "bus-off";
    case CanIoStatus::kDown:
      return "interface down";
    case CanIoStatus::kBadFrame:
      return "bad frame";
    case CanIoStatus::kError:
      return "error";
  }
  return "?";
}

bool passesFilters(const std::vector<CanFilter>& filters, const CanFrame& frame) noexcept {
  if (filters.empty() || frame.isError()) {
    return true;
  }
  for (const CanFilter& f : filters) {
    if ((frame.id & f.mask) == (f.id & f.mask)) {
      return true;
    }
  }
  return false;
}

}  // namespace skillsynth::can
