// The SocketCAN backend on a real kernel interface. Needs AF_CAN and a vcan
// interface (SKILLSYNTH_VCAN, default vcan0): the RT VM has both. Where
// either is missing every test reports SKIPPED with the reason; only the
// refusal message is checked everywhere.

#include <gtest/gtest.h>
#include <net/if.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "skillsynth/can/bus_error.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/socketcan/socketcan_bus.hpp"

namespace skillsynth::can {
namespace {

std::string vcanName() {
  const char* v = std::getenv("SKILLSYNTH_VCAN");
  return v != nullptr && *v != '\0' ? v : "vcan0";
}

// Empty when the real test can run, else why not.
std::string whyNotRunnable() {
  std::string reason;
  if (!socketCanAvailable(&reason)) {
    return "no AF_CAN in this kernel: " + reason;
  }
  if (if_nametoindex(vcanName().c_str()) == 0) {
    return "no interface " + vcanName() + " (ip link add dev " + vcanName() +
           " type vcan && ip link set up " + vcanName() + ")";
  }
  return "";
}

#define SKIP_WITHOUT_VCAN()                                   \
  do {                                                        \
    const std::string why = whyNotRunnable();                 \
    if (!why.empty()) {                                       \
      GTEST_SKIP() << "SocketCAN test not run here: " << why; \
    }                                                         \
  } while (false)

bool receiveWithin(SocketCanBus& bus, CanFrame& f, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    if (bus.tryReceive(f) == CanIoStatus::kOk) {
      return true;
    }
    (void)bus.waitReadable(1'000'000);
  }
  return false;
}

TEST(SocketCan, RefusalNamesTheInterfaceAndTheStep) {
  try {
    SocketCanBus bus("skillsynth_nx0", {});
    FAIL() << "opened an interface that does not exist";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("skillsynth_nx0"), std::string::npos) << m;
    // Without AF_CAN the socket() call is refused, with it the interface lookup.
    const bool no_af_can = m.find("no AF_CAN") != std::string::npos;
    const bool no_iface = m.find("no such interface") != std::string::npos;
    EXPECT_TRUE(no_af_can || no_iface) << m;
    EXPECT_EQ(no_af_can, !socketCanAvailable()) << m;
  }
}

TEST(SocketCan, RoundTripWithTimestampAndFilters) {
  SKIP_WITHOUT_VCAN();
  CanBusOptions only_tpdo;
  only_tpdo.filters = {{0x180, 0x780}};
  SocketCanBus tx(vcanName(), {});
  SocketCanBus rx(vcanName(), only_tpdo);
  CanFrame f;
  while (rx.tryReceive(f) == CanIoStatus::kOk) {
  }
  ASSERT_EQ(tx.trySend(cia301::makeSync()), CanIoStatus::kOk);  // filtered out
  CanFrame pdo = makeFrame(0x185, 8);
  pdo.data[0] = 0x37;
  pdo.data[7] = 0x99;
  ASSERT_EQ(tx.trySend(pdo), CanIoStatus::kOk);
  ASSERT_TRUE(receiveWithin(rx, f, 500));
  EXPECT_EQ(f.id, 0x185U);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x37);
  EXPECT_EQ(f.data[7], 0x99);
  EXPECT_GT(f.stamp_ns, 0);  // SO_TIMESTAMP
  EXPECT_EQ(rx.tryReceive(f), CanIoStatus::kWouldBlock);
  EXPECT_EQ(rx.droppedFrames(), 0U);
}

TEST(SocketCan, NonBlockingReceiveOnAnEmptyQueue) {
  SKIP_WITHOUT_VCAN();
  SocketCanBus rx(vcanName(), {});
  CanFrame f;
  while (rx.tryReceive(f) == CanIoStatus::kOk) {
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.tryReceive(f), CanIoStatus::kWouldBlock);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(50));
}

TEST(SocketCan, FdFramesWhenTheInterfaceTakesThem) {
  SKIP_WITHOUT_VCAN();
  CanBusOptions fd;
  fd.fd = true;
  std::unique_ptr<SocketCanBus> tx;
  try {
    tx = std::make_unique<SocketCanBus>(vcanName(), fd);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "CAN FD not offered by " << vcanName() << ": " << e.what();
  }
  SocketCanBus rx(vcanName(), fd);
  CanFrame f = makeFrame(0x123, 64);
  f.flags = kFlagFd | kFlagBrs;
  f.data[63] = 0x5A;
  const CanIoStatus s = tx->trySend(f);
  if (s != CanIoStatus::kOk) {
    GTEST_SKIP() << vcanName() << " refuses FD frames (mtu 16?): " << toString(s);
  }
  CanFrame got;
  ASSERT_TRUE(receiveWithin(rx, got, 500));
  EXPECT_TRUE(got.isFd());
  EXPECT_EQ(got.len, 64);
  EXPECT_EQ(got.data[63], 0x5A);
}

}  // namespace
}  // namespace skillsynth::can
