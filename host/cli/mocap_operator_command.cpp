// `skillsynth mocap-operator --to ADDR:PORT`: a synthetic operator for the
// calibration session (`calibrate --capture`) without a mocap system or a
// person. It watches the setpoints commanded to the robot over DDS, and
// after a reaction time shapes its hand like the commanded posture (a first-
// order lag), so its fingertips in its own hand frame are
//   h = s R g + t,   g = the robot's fingertip (forward kinematics, mm),
// i.e. [g 1] = [h 1] M_true with M_true written by --truth-out, plus marker
// noise, a hand drifting in the room, and on request occluded markers and a
// hand that never holds still (--wander-mm). It streams marker packets
// (teleop/marker_packet.hpp) at --rate: ids 1-3 the base markers (Hand top,
// Hand right, Hand left), then one per finger in --fingers order.

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "marker_options.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/interrupt.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/pose.hpp"
#include "skillsynth/host/teleop/calibration_postures.hpp"
#include "skillsynth/host/teleop/marker_packet.hpp"
#include "skillsynth/host/teleop/synthetic_operator.hpp"
#include "skillsynth/host/teleop/udp_socket.hpp"

namespace skillsynth::cli {
namespace {

namespace tp = host::teleop;
namespace dds = host::dds;
using host::InputError;

struct OperatorOptions {
  std::string to = "127.0.0.1:22225";
  std::string description = "config/gifu_hand.yaml";
  std::string fingers = "thumb,index,middle,ring";
  std::string rotation_deg = "0,0,0";
  std::string offset_mm = "0,0,0";
  double scale = 1.0;
  std::string truth_out;
  double rate_hz = 30.0;
  double noise_mm = 0.3;
  double reaction_s = 0.3;
  double lag_s = 0.15;
  double wander_mm = 0.0;
  std::vector<std::string> occlude;
  double duration_s = 60.0;
  bool no_robot = false;
  std::string posture;
  std::string postures;
  std::string robot;
  std::uint32_t domain = 0;
  std::string security;
  unsigned seed = 1;
  bool json = false;
};

Eigen::Vector3d triple(const std::string& text, const std::string& field) {
  const auto parts = splitComma(text);
  Eigen::Vector3d v;
  try {
    if (parts.size() != 3) {
      throw std::invalid_argument("count");
    }
    for (int k = 0; k < 3; ++k) {
      v[k] = std::stod(parts[static_cast<std::size_t>(k)]);
    }
  } catch (const std::exception&) {
    throw InputError(field + ": expected three numbers X,Y,Z, got '" + text + "'");
  }
  return v;
}

/// Where the hand starts: --posture (or the first posture with --no-robot),
/// else every joint at 0.
std::vector<double> startPosture(const OperatorOptions& o, const hal::RobotConfig& config) {
  if (o.posture.empty() && !o.no_robot) {
    return std::vector<double>(config.actuators.size(), 0.0);
  }
  std::vector<std::string> names;
  std::vector<tp::JointLimit> limits;
  for (const auto& a : config.actuators) {
    names.push_back(a.name);
    limits.push_back(
        {a.limits.position_min_rad, a.limits.position_max_rad, a.limits.velocity_max_rad_s});
  }
  const auto postures = o.postures.empty() ? tp::defaultCalibrationPostures()
                                           : tp::readCalibrationPostures(o.postures);
  const std::string want = o.posture.empty() ? postures.front().name : o.posture;
  const auto it =
      std::find_if(postures.begin(), postures.end(), [&](const auto& p) { return p.name == want; });
  if (it == postures.end()) {
    throw InputError("--posture: no posture '" + want + "'");
  }
  return tp::postureVector(*it, names, limits,
                           o.postures.empty() ? "built-in postures" : o.postures);
}

/// The position setpoints for this robot taken from the reader, each
/// handed to the reaction delay; returns how many.
std::uint64_t takeSetpoints(const OperatorOptions& o, dds::Reader<dds::Setpoint>& reader,
                            std::size_t joints, std::int64_t now_ns, tp::ReactionDelay& delay,
                            std::vector<dds::Setpoint>& batch) {
  batch.clear();
  reader.takeAll(batch);
  std::uint64_t taken = 0;
  for (const auto& sp : batch) {
    if ((o.robot.empty() || dds::robotIdOf(sp.robot_id) == o.robot) && sp.joint_count == joints &&
        sp.mode == skillsynth_proto_SETPOINT_MODE_POSITION) {
      delay.push(now_ns, std::vector<double>(sp.position_rad, sp.position_rad + joints));
      ++taken;
    }
  }
  return taken;
}

int runOperator(const OperatorOptions& o) {
  const auto robot = host::kinematics::loadRobotKinematics(o.description);
  const hal::RobotConfig config = hal::loadRobotConfig(o.description);
  std::vector<std::string> names;
  for (const auto& a : config.actuators) {
    names.push_back(a.name);
  }
  const std::vector<std::string> fingers = splitComma(o.fingers);
  const tp::FingertipKinematics fk(robot, fingers, names);
  std::vector<std::string> markers = {"Hand top", "Hand right", "Hand left"};
  markers.insert(markers.end(), fingers.begin(), fingers.end());
  std::vector<tp::MarkerOcclusion> occlusions;
  for (const auto& text : o.occlude) {
    occlusions.push_back(tp::parseOcclusion(text, markers));
  }
  tp::OperatorMap map;
  const Eigen::Vector3d rpy = triple(o.rotation_deg, "--true-rotation-deg") * M_PI / 180.0;
  map.r = host::kinematics::poseFromRpy(Eigen::Vector3d::Zero(), rpy).linear();
  map.t_mm = triple(o.offset_mm, "--true-offset-mm");
  map.scale = o.scale;
  if (!o.truth_out.empty()) {
    base::writeFileAtomically(o.truth_out, host::calib::formatCalibrationYaml(
                                               tp::operatorTruth(map), "mocap-operator (truth)"));
  }
  tp::OperatorMotion motion;
  motion.lag_s = o.lag_s;
  motion.noise_mm = o.noise_mm;
  motion.wander_mm = o.wander_mm;
  motion.seed = o.seed;
  tp::SyntheticOperator hand(fk, map, motion, occlusions, startPosture(o, config));

  std::string address;
  std::uint16_t port = 0;
  tp::parseEndpoint(o.to, "--to", address, port);
  tp::UdpSender sender(address, port);
  dds::installInterruptHandler();
  std::unique_ptr<dds::Domain> domain;
  std::unique_ptr<dds::Reader<dds::Setpoint>> setpoints;
  if (!o.no_robot) {
    domain = std::make_unique<dds::Domain>(o.domain, o.security);
    setpoints = std::make_unique<dds::Reader<dds::Setpoint>>(*domain);
  }
  std::cerr << "mocap-operator: streaming to " << o.to << ", markers 1 Hand top, 2 Hand right, 3 "
            << "Hand left";
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    std::cerr << ", " << f + 4 << " " << fingers[f];
  }
  std::cerr << (o.no_robot ? "" : "; following the setpoints on domain " + std::to_string(o.domain))
            << "\n";

  tp::ReactionDelay delay(o.reaction_s);
  std::vector<dds::Setpoint> batch;
  const double dt = 1.0 / o.rate_hz;
  const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::int64_t t0 = dds::monotonicNs();
  std::uint32_t frame = 0;
  std::uint64_t setpoints_seen = 0;
  while (!dds::interrupted()) {
    const std::int64_t now = dds::monotonicNs();
    const double ts = static_cast<double>(now - t0) * 1e-9;
    if (ts > o.duration_s) {
      break;
    }
    if (setpoints) {
      setpoints_seen += takeSetpoints(o, *setpoints, names.size(), now, delay, batch);
      if (std::optional<std::vector<double>> target = delay.due(now)) {
        hand.setTarget(std::move(*target));
      }
    }
    ++frame;
    (void)sender.send(
        tp::encodeMarkerPacket(hand.frame(frame, ts, dt, static_cast<std::uint64_t>(now / 1000))));
    dds::sleepUntilUnlessInterrupted(t0 + static_cast<std::int64_t>(frame) * period_ns);
  }
  if (o.json) {
    std::cout << nlohmann::json{{"frames", frame}, {"setpoints_seen", setpoints_seen}}.dump()
              << "\n";
  }
  std::cerr << "mocap-operator: " << frame << " frames sent, " << setpoints_seen
            << " setpoints seen\n";
  return kExitOk;
}

const CommandRegistration kRegistration{
    "mocap-operator",
    "a synthetic operator for calibrate --capture: mimics the postures commanded over DDS with a "
    "known human-to-robot map, noise and occlusions, streamed as marker packets over UDP",
    [](CLI::App& sub) {
      auto o = std::make_shared<OperatorOptions>();
      sub.add_option("--to", o->to, "UDP address to send the marker packets to, ADDR:PORT")
          ->capture_default_str();
      sub.add_option("--description", o->description, "robot description (kinematics)")
          ->capture_default_str();
      sub.add_option("--fingers", o->fingers, "fingertip markers 4, 5, ... in this order")
          ->capture_default_str();
      sub.add_option("--true-rotation-deg", o->rotation_deg,
                     "R of h = s R g + t: roll,pitch,yaw (deg)")
          ->capture_default_str();
      sub.add_option("--true-offset-mm", o->offset_mm, "t of h = s R g + t (mm)")
          ->capture_default_str();
      sub.add_option("--true-scale", o->scale, "s of h = s R g + t")
          ->capture_default_str()
          ->check(CLI::Range(0.2, 5.0));
      sub.add_option("--truth-out", o->truth_out,
                     "write M_true ([g 1] = [h 1] M) as a calibration YAML here");
      sub.add_option("--rate", o->rate_hz, "frames per second")
          ->capture_default_str()
          ->check(CLI::Range(1.0, 1000.0));
      sub.add_option("--noise-mm", o->noise_mm, "marker noise, standard deviation per axis")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--reaction", o->reaction_s, "seconds before the operator follows a setpoint")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--lag", o->lag_s, "time constant of the operator's hand (s)")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option(
             "--wander-mm", o->wander_mm,
             "fingertips circle with this radius all the time (a hand that never holds still)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--occlude", o->occlude,
                     "FINGER@FIRST:LAST: the marker is NaN in frames FIRST..LAST (repeatable)");
      sub.add_option("--duration", o->duration_s, "stop after S seconds (or on SIGINT/SIGTERM)")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub.add_flag("--no-robot", o->no_robot, "no DDS: hold --posture (default the first)");
      sub.add_option("--posture", o->posture, "the posture held until a setpoint comes");
      sub.add_option("--postures", o->postures, "postures YAML (as calibrate --postures)");
      addRobotOption(sub, o->robot, "follow this robot id's setpoints (default: any)");
      addDomainOptions(sub, o->domain, o->security);
      sub.add_option("--seed", o->seed, "noise seed")->capture_default_str();
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runOperator(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
