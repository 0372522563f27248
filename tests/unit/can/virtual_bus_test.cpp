// The virtual bus fails the way SocketCAN fails: filters, full receive
// queues (dropped and counted), bus-off (error frame, sends refused), FD
// frames on a classic bus.

#include <gtest/gtest.h>

#include "skillsynth/can/bus_error.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/virtual/virtual_can_network.hpp"

namespace skillsynth::can {
namespace {

TEST(VirtualBus, DeliversToEveryOtherEndpointThroughFilters) {
  VirtualCanNetwork net("vbus0");
  auto a = net.open({});
  auto b = net.open({});
  CanBusOptions only_tpdo;
  only_tpdo.filters = {{0x180, 0x780}};  // 0x180..0x1FF
  auto c = net.open(only_tpdo);
  ASSERT_EQ(a->trySend(cia301::makeSync()), CanIoStatus::kOk);
  ASSERT_EQ(a->trySend(makeFrame(0x185, 8)), CanIoStatus::kOk);
  CanFrame f;
  EXPECT_EQ(a->tryReceive(f), CanIoStatus::kWouldBlock);  // not to the sender
  ASSERT_EQ(b->tryReceive(f), CanIoStatus::kOk);
  EXPECT_EQ(f.id, 0x080U);
  ASSERT_EQ(b->tryReceive(f), CanIoStatus::kOk);
  EXPECT_EQ(f.id, 0x185U);
  ASSERT_EQ(c->tryReceive(f), CanIoStatus::kOk);
  EXPECT_EQ(f.id, 0x185U);
  EXPECT_EQ(c->tryReceive(f), CanIoStatus::kWouldBlock);
  EXPECT_EQ(net.framesCarried(), 2U);
}

TEST(VirtualBus, FullQueueDropsAndCounts) {
  VirtualCanNetwork net("vbus0");
  auto tx = net.open({});
  CanBusOptions small;
  small.receive_capacity = 4;
  auto rx = net.open(small);
  for (std::uint32_t i = 0; i < 10; ++i) {
    ASSERT_EQ(tx->trySend(makeFrame(0x100 + i, 1)), CanIoStatus::kOk);
  }
  EXPECT_EQ(rx->droppedFrames(), 6U);
  CanFrame f;
  for (std::uint32_t i = 0; i < 4; ++i) {
    ASSERT_EQ(rx->tryReceive(f), CanIoStatus::kOk);
    EXPECT_EQ(f.id, 0x100 + i);  // the oldest kept, the newest lost
  }
}

TEST(VirtualBus, BusOffRefusesSendsAndDeliversTheErrorFrame) {
  VirtualCanNetwork net("vbus0");
  auto a = net.open({});
  CanBusOptions no_errors;
  no_errors.error_frames = false;
  auto quiet = net.open(no_errors);
  net.injectBusOff();
  EXPECT_EQ(a->trySend(cia301::makeSync()), CanIoStatus::kBusOff);
  CanFrame f;
  ASSERT_EQ(a->tryReceive(f), CanIoStatus::kOk);
  EXPECT_TRUE(decodeBusError(f).bus_off);
  EXPECT_EQ(quiet->tryReceive(f), CanIoStatus::kWouldBlock);
  net.recover();
  ASSERT_EQ(a->tryReceive(f), CanIoStatus::kOk);
  EXPECT_TRUE(decodeBusError(f).restarted);
  EXPECT_EQ(a->trySend(cia301::makeSync()), CanIoStatus::kOk);
}

TEST(VirtualBus, ErrorPassiveAndFdRules) {
  VirtualCanNetwork net("vbus0");
  auto a = net.open({});
  net.injectErrorFrame(makeErrorPassiveFrame());
  CanFrame f;
  ASSERT_EQ(a->tryReceive(f), CanIoStatus::kOk);
  EXPECT_TRUE(decodeBusError(f).error_passive);
  EXPECT_FALSE(decodeBusError(f).bus_off);
  CanFrame fd = makeFrame(0x100, 12);
  fd.flags = kFlagFd;
  EXPECT_EQ(a->trySend(fd), CanIoStatus::kBadFrame);
  EXPECT_EQ(a->trySend(makeFrame(0x100, 9)), CanIoStatus::kBadFrame);
  EXPECT_EQ(a->trySend(makeFrame(0x800, 1)), CanIoStatus::kBadFrame);  // beyond 11 bits
  CanBusOptions want_fd;
  want_fd.fd = true;
  EXPECT_THROW((void)net.open(want_fd), std::invalid_argument);

  VirtualCanNetwork fd_net("vbusfd", true);
  auto x = fd_net.open(want_fd);
  auto y = fd_net.open(want_fd);
  auto classic = fd_net.open({});
  ASSERT_EQ(x->trySend(fd), CanIoStatus::kOk);
  ASSERT_EQ(y->tryReceive(f), CanIoStatus::kOk);
  EXPECT_EQ(f.len, 12);
  EXPECT_EQ(classic->tryReceive(f), CanIoStatus::kWouldBlock);  // CAN_RAW_FD_FRAMES off
}

TEST(VirtualBus, ListenerAnswersInsideTheSendersCall) {
  VirtualCanNetwork net("vbus0");
  auto controller = net.open({});
  auto drive = net.open({});
  VirtualCanEndpoint* d = drive.get();
  drive->setListener([d](const CanFrame& f) {
    if (cia301::isSync(f)) {
      (void)d->trySend(makeFrame(0x181, 8));
    }
  });
  ASSERT_EQ(controller->trySend(cia301::makeSync()), CanIoStatus::kOk);
  CanFrame f;
  ASSERT_EQ(controller->tryReceive(f), CanIoStatus::kOk);
  EXPECT_EQ(f.id, 0x181U);
}

}  // namespace
}  // namespace skillsynth::can
