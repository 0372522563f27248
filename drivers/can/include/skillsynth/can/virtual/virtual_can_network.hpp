#pragma once
// An in-process CAN bus: any number of endpoints, each a CanBus, every frame
// sent by one delivered to every other whose filters accept it. It fails the
// way SocketCAN fails: a full receive queue drops and counts the frame
// (SO_RXQ_OVFL), a bus-off bus refuses sends with kBusOff and delivers the
// kernel's error frames, a frame too long for the bus is kBadFrame.
//
// Delivery is synchronous and single-threaded: trySend() runs the receivers'
// delivery before it returns, including a listener's reaction (an emulated
// drive answering SYNC with its TPDO inside the same call). All endpoints of
// one network belong to one thread; no lock is taken, nothing is allocated
// after open().

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "skillsynth/can/can_bus.hpp"

namespace skillsynth::can {

class VirtualCanEndpoint;

/// Called for every frame an endpoint accepts, instead of queueing it. Runs
/// inside the sender's trySend(); may itself send.
using FrameListener = std::function<void(const CanFrame&)>;

class VirtualCanNetwork {
 public:
  /// `name` stands for the interface in messages; `fd`: the bus carries CAN FD.
  explicit VirtualCanNetwork(std::string name, bool fd = false);
  ~VirtualCanNetwork();
  VirtualCanNetwork(const VirtualCanNetwork&) = delete;
  VirtualCanNetwork& operator=(const VirtualCanNetwork&) = delete;

  /// A new endpoint with its own filters and receive queue. Non-RT. The
  /// endpoint must not outlive the network.
  [[nodiscard]] std::unique_ptr<VirtualCanEndpoint> open(const CanBusOptions& options);

  /// Fault injection, same thread as the endpoints. Bus-off: every endpoint
  /// that takes error frames receives CAN_ERR_BUSOFF and sends fail with
  /// kBusOff until recover() (which delivers CAN_ERR_RESTARTED).
  void injectBusOff() noexcept;
  void recover() noexcept;
  /// Delivers `error_frame` to every endpoint that takes error frames.
  void injectErrorFrame(const CanFrame& error_frame) noexcept;

  [[nodiscard]] bool busOff() const noexcept { return bus_off_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] bool fd() const noexcept { return fd_; }
  /// Frames carried since construction (data frames only).
  [[nodiscard]] std::uint64_t framesCarried() const noexcept { return frames_carried_; }

 private:
  friend class VirtualCanEndpoint;
  void detach(VirtualCanEndpoint* endpoint) noexcept;
  [[nodiscard]] CanIoStatus carry(const VirtualCanEndpoint* sender, const CanFrame& frame) noexcept;
  void broadcastError(const CanFrame& frame) noexcept;

  std::string name_;
  bool fd_;
  bool bus_off_ = false;
  std::uint64_t frames_carried_ = 0;
  std::vector<VirtualCanEndpoint*> endpoints_;
};

class VirtualCanEndpoint final : public CanBus {
 public:
  VirtualCanEndpoint(VirtualCanNetwork& network, CanBusOptions options);
  ~VirtualCanEndpoint() override;
  VirtualCanEndpoint(const VirtualCanEndpoint&) = delete;
  VirtualCanEndpoint& operator=(const VirtualCanEndpoint&) = delete;

  [[nodiscard]] CanIoStatus tryReceive(CanFrame& frame) noexcept override;
  [[nodiscard]] CanIoStatus trySend(const CanFrame& frame) noexcept override;
  [[nodiscard]] std::uint64_t droppedFrames() const noexcept override { return dropped_; }
  /// Synchronous delivery: a frame is either queued already or not coming.
  [[nodiscard]] bool waitReadable(std::int64_t timeout_ns) noexcept override;
  [[nodiscard]] const std::string& name() const noexcept override { return network_->name(); }

  /// Frames accepted by this endpoint go to `listener` instead of the queue.
  /// Non-RT; set before traffic starts.
  void setListener(FrameListener listener) { listener_ = std::move(listener); }
  [[nodiscard]] std::size_t queued() const noexcept { return count_; }

 private:
  friend class VirtualCanNetwork;
  void deliver(const CanFrame& frame) noexcept;

  VirtualCanNetwork* network_;
  CanBusOptions options_;
  std::vector<CanFrame> ring_;  // sized once in the constructor
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
  FrameListener listener_;
};

}  // namespace skillsynth::can
