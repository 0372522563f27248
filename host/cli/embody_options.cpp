#include "embody_options.hpp"

#include "skillsynth/host/kinematics/pose.hpp"

namespace skillsynth::cli {

namespace kin = host::kinematics;

host::learn::EmbodimentOptions embodimentOptions(const EmbodyCliOptions& o) {
  host::learn::EmbodimentOptions eo;
  eo.free_offset = o.free.find("offset") != std::string::npos;
  eo.free_rotation = o.free.find("rotation") != std::string::npos;
  eo.free_scale = o.free.find("scale") != std::string::npos;
  eo.smoothing_window = o.window;
  eo.cma.seed = o.seed;
  eo.cma.max_evaluations = o.max_evaluations;
  return eo;
}

Eigen::Matrix3d fixedToolRotation(const EmbodyCliOptions& o,
                                  const host::learn::EmbodimentTarget& target) {
  return o.tool_rotvec.empty()
             ? kin::rotationFromVector(target.tool_rotvec_rad)
             : Eigen::Matrix3d(
                   kin::parseTarget("0,0,0," + o.tool_rotvec, "--tool-rotvec").pose.linear());
}

}  // namespace skillsynth::cli
