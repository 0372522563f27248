// Start-up failures name the node, the actuator and what it stuck in: a node
// that never boots, a drive that refuses an SDO, a drive that never leaves
// SWITCH ON DISABLED.

#include <gtest/gtest.h>

#include <string>

#include "can_bench.hpp"
#include "skillsynth/can/can_backend.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/cia402.hpp"
#include "skillsynth/can/pdo_codec.hpp"

namespace skillsynth::can::bench {
namespace {

struct Ur5 {
  Ur5()
      : robot(hal::loadRobotConfig(configPath("ur5.yaml"))),
        config(loadCanConfig(configPath("ur5.yaml"), robot)) {
    config.cia402.state_timeout_s = 0.05;  // the failures below are waited for
    config.cia402.sdo_timeout_s = 0.02;
  }
  hal::RobotConfig robot;
  CanConfig config;
};

std::string startError(hal::HardwareInterface& hw) {
  try {
    hw.start();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(CanStartup, ANodeThatNeverBootsIsNamed) {
  Ur5 u;
  u.config.cia402.drives[4].node_id = 42;         // wrist_2 configured on a node nobody answers for
  sim::VirtualCanRig rig(u.robot, Ur5().config);  // the drives as they really are
  // The controller's view, on the same virtual buses, with the wrong node id.
  std::vector<std::unique_ptr<CanBus>> ends;
  for (std::size_t b = 0; b < u.config.buses.size(); ++b) {
    ends.push_back(rig.network(b).open(CanBackend::controllerOptions(u.config, b)));
  }
  CanBackend wrong(u.robot, u.config, std::move(ends));
  const std::string e = startError(wrong.hardware());
  EXPECT_NE(e.find("no boot-up message"), std::string::npos) << e;
  EXPECT_NE(e.find("wrist_2 (node 42 on can1)"), std::string::npos) << e;
}

TEST(CanStartup, ARefusedSdoNamesTheObjectAndTheAbortCode) {
  Ur5 u;
  // A fake drive on node 1 that boots and aborts every SDO with 06090030h.
  u.robot.actuators.resize(1);
  u.config.cia402.drives.resize(1);
  u.config.buses.resize(1);
  VirtualCanNetwork net("can0");
  auto drive = net.open({});
  VirtualCanEndpoint* d = drive.get();
  drive->setListener([d](const CanFrame& f) {
    if (const auto nmt = cia301::decodeNmt(f)) {
      (void)d->trySend(cia301::makeHeartbeat(1, cia301::NmtState::kBootUp));
    } else if (const auto sdo = cia301::decodeSdoRequest(f)) {
      (void)d->trySend(
          cia301::makeSdoAbort(cia301::kSdoResponseBase, 1, sdo->at, cia301::kAbortValueRange));
    }
  });
  std::vector<std::unique_ptr<CanBus>> ends;
  ends.push_back(net.open(CanBackend::controllerOptions(u.config, 0)));
  CanBackend backend(u.robot, u.config, std::move(ends));
  const std::string e = startError(backend.hardware());
  EXPECT_NE(e.find("shoulder_pan (node 1): SDO write 6060h:00 = 0x0A"), std::string::npos) << e;
  EXPECT_NE(e.find("aborted by the drive, code 0x06090030"), std::string::npos) << e;
}

TEST(CanStartup, ADriveStuckInSwitchOnDisabledIsNamedWithItsState) {
  Ur5 u;
  u.robot.actuators.resize(1);
  u.config.cia402.drives.resize(1);
  u.config.buses.resize(1);
  // Boots, acknowledges every SDO, answers SYNC with a statusword that stays
  // SWITCH ON DISABLED whatever the controlword says.
  VirtualCanNetwork net("can0");
  auto drive = net.open({});
  VirtualCanEndpoint* d = drive.get();
  drive->setListener([d](const CanFrame& f) {
    if (cia301::decodeNmt(f)) {
      (void)d->trySend(cia301::makeHeartbeat(1, cia301::NmtState::kBootUp));
    } else if (const auto sdo = cia301::decodeSdoRequest(f)) {
      (void)d->trySend(cia301::makeSdoDownloadAck(1, sdo->at));
    } else if (cia301::isSync(f)) {
      (void)d->trySend(encodeTxPdo1(1, TxPdo1{0x0250, 0, 0}));
    }
  });
  std::vector<std::unique_ptr<CanBus>> ends;
  ends.push_back(net.open(CanBackend::controllerOptions(u.config, 0)));
  CanBackend backend(u.robot, u.config, std::move(ends));
  const std::string e = startError(backend.hardware());
  EXPECT_NE(e.find("shoulder_pan (node 1) stuck in SWITCH ON DISABLED (statusword 0x0250)"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace skillsynth::can::bench
