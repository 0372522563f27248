#include "skillsynth/host/dds/homing_watch.hpp"

#include <stdexcept>

#include "skillsynth/host/dds/status_text.hpp"

namespace skillsynth::host::dds {

std::uint32_t homingMask(const std::vector<std::string>& names,
                         const std::vector<std::string>& wanted, const std::string& robot) {
  std::uint32_t mask = 0;
  for (const std::string& name : wanted) {
    bool found = false;
    // The mask has 32 bits: a joint beyond them cannot be asked for alone.
    for (std::uint32_t i = 0; i < names.size() && i < 32; ++i) {
      if (names[i] == name) {
        mask |= std::uint32_t{1} << i;
        found = true;
      }
    }
    if (!found) {
      std::string said = "'" + name + "' is not a joint of ";
      said += robot;
      said += " (";
      for (std::size_t i = 0; i < names.size(); ++i) {
        said += (i == 0 ? "" : ", ") + names[i];
      }
      said += ")";
      throw std::invalid_argument(said);
    }
  }
  return mask;
}

bool everyAskedJointReferenced(const Status& status, std::uint32_t mask) noexcept {
  const std::uint32_t asked = mask != 0 ? mask : status.homing_mask;
  return (status.referenced_mask & asked) == asked;
}

HomingWatch::HomingWatch(const std::vector<std::string>& names) : joints_(names.size()) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    joints_[i].name = names[i];
  }
}

std::vector<std::uint32_t> HomingWatch::update(const Status& status, double elapsed_s) {
  std::vector<std::uint32_t> changed;
  for (std::uint32_t i = 0; i < joints_.size(); ++i) {
    JointHoming& j = joints_[i];
    const std::uint8_t phase = status.homing_phase[i];
    if (phase == j.phase) {
      continue;
    }
    j.phase = phase;
    if (phase == kHomingPhaseDone && j.done_after_s < 0.0) {
      j.done_after_s = elapsed_s;
    }
    changed.push_back(i);
  }
  return changed;
}

}  // namespace skillsynth::host::dds
