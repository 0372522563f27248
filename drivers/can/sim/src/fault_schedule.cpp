#include "skillsynth/can/sim/fault_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace skillsynth::can::sim {
namespace {

template <class Named>
std::optional<std::size_t> indexOf(const std::vector<Named>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) {
      return i;
    }
  }
  return std::nullopt;
}

std::optional<double> parseSeconds(const std::string& text) {
  try {
    std::size_t used = 0;
    const double s = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(s) || s < 0.0) {
      return std::nullopt;
    }
    return s;
  } catch (const std::exception&) {  // std::stod: not a number, or out of range
    return std::nullopt;
  }
}

}  // namespace

std::string_view optionName(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::kDropTpdo:
      return "drop-tpdo";
    case FaultKind::kEmergency:
      return "emcy";
    case FaultKind::kBusOff:
      return "bus-off";
  }
  return "?";
}

ScheduledFault parseScheduledFault(FaultKind kind, const std::string& text,
                                   const hal::RobotConfig& robot, const CanConfig& config) {
  const std::string said = "--" + std::string(optionName(kind)) + " " + text + ": ";
  const std::size_t at = text.find('@');
  const std::optional<double> at_s =
      at == std::string::npos || at == 0 ? std::nullopt : parseSeconds(text.substr(at + 1));
  if (!at_s) {
    throw std::invalid_argument(said + "expected NAME@SECONDS");
  }
  ScheduledFault fault;
  fault.kind = kind;
  fault.target = text.substr(0, at);
  fault.at_s = *at_s;
  const std::optional<std::size_t> index =
      kind == FaultKind::kBusOff ? indexOf(config.buses, fault.target)
      : config.has_cia402        ? indexOf(robot.actuators, fault.target)
                                 : std::nullopt;
  if (!index) {
    throw std::invalid_argument(said + "no such " +
                                (kind == FaultKind::kBusOff ? "bus" : "CiA 402 actuator"));
  }
  fault.index = *index;
  return fault;
}

void FaultSchedule::add(ScheduledFault fault) {
  const auto later =
      std::upper_bound(faults_.begin() + static_cast<std::ptrdiff_t>(next_), faults_.end(),
                       fault.at_s, [](double t, const ScheduledFault& f) { return t < f.at_s; });
  faults_.insert(later, std::move(fault));
}

}  // namespace skillsynth::can::sim
