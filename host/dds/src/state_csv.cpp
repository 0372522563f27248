#include "skillsynth/host/dds/state_csv.hpp"

#include <algorithm>
#include <sstream>

namespace skillsynth::host::dds {

std::string jointLabelOf(const std::vector<std::string>& names, std::uint32_t j) {
  return j < names.size() ? names[j] : "j" + std::to_string(j);
}

std::string StateCsv::textFor(const State& state, const std::vector<std::string>& names) {
  std::ostringstream csv;
  const std::uint32_t n = std::min<std::uint32_t>(state.joint_count, skillsynth_proto_MAX_JOINTS);
  if (!header_done_) {
    csv << "# skillsynth monitor: JointState stream (SI units)\n";
    csv << "t,cycle,state";
    for (const char* field : {"pos_rad", "ref_rad", "cmd_a", "cur_a"}) {
      for (std::uint32_t j = 0; j < n; ++j) {
        csv << "," << jointLabelOf(names, j) << "_" << field;
      }
    }
    csv << "\n";
    header_done_ = true;
    first_stamp_ns_ = state.stamp_ns;
  }
  csv.precision(9);
  csv << static_cast<double>(state.stamp_ns - first_stamp_ns_) * 1e-9 << "," << state.cycle << ","
      << static_cast<int>(state.safety_state);
  csv.precision(17);
  for (const double* a :
       {state.position_rad, state.reference_rad, state.command_a, state.current_a}) {
    for (std::uint32_t j = 0; j < n; ++j) {
      csv << "," << a[j];
    }
  }
  csv << "\n";
  ++rows_;
  return csv.str();
}

}  // namespace skillsynth::host::dds
