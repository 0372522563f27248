#include "skillsynth/can/virtual/virtual_can_network.hpp"

#include <algorithm>
#include <stdexcept>

#include "skillsynth/can/bus_error.hpp"

namespace skillsynth::can {

VirtualCanNetwork::VirtualCanNetwork(std::string name, bool fd) : name_(std::move(name)), fd_(fd) {
  endpoints_.reserve(16);
}

VirtualCanNetwork::~VirtualCanNetwork() {
  for (VirtualCanEndpoint* e : endpoints_) {
    e->network_ = nullptr;
  }
}

std::unique_ptr<VirtualCanEndpoint> VirtualCanNetwork::open(const CanBusOptions& options) {
  if (options.fd && !fd_) {
    throw std::invalid_argument(name_ + ": CAN FD requested on a classic CAN bus");
  }
  auto endpoint = std::make_unique<VirtualCanEndpoint>(*this, options);
  endpoints_.push_back(endpoint.get());
  return endpoint;
}

void VirtualCanNetwork::detach(VirtualCanEndpoint* endpoint) noexcept {
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
}

CanIoStatus VirtualCanNetwork::carry(const VirtualCanEndpoint* sender,
                                     const CanFrame& frame) noexcept {
  if (bus_off_) {
    return CanIoStatus::kBusOff;
  }
  const std::uint8_t max_len = frame.isFd() ? kFdMaxLen : kClassicMaxLen;
  if (frame.len > max_len || frame.isError() || (frame.isFd() && !fd_) ||
      frame.id > (frame.isExtended() ? 0x1FFFFFFFU : 0x7FFU)) {
    return CanIoStatus::kBadFrame;
  }
  ++frames_carried_;
  // Index loop: a listener may open no endpoint (non-RT only), but it may send,
  // which re-enters carry() on the same, unchanged list.
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    VirtualCanEndpoint* e = endpoints_[i];
    if (e == sender || (frame.isFd() && !e->options_.fd) ||
        !passesFilters(e->options_.filters, frame)) {
      continue;
    }
    e->deliver(frame);
  }
  return CanIoStatus::kOk;
}

void VirtualCanNetwork::broadcastError(const CanFrame& frame) noexcept {
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    if (endpoints_[i]->options_.error_frames) {
      endpoints_[i]->deliver(frame);
    }
  }
}

void VirtualCanNetwork::injectBusOff() noexcept {
  bus_off_ = true;
  broadcastError(makeBusOffErrorFrame());
}

void VirtualCanNetwork::recover() noexcept {
  if (bus_off_) {
    bus_off_ = false;
    broadcastError(makeRestartedErrorFrame());
  }
}

void VirtualCanNetwork::injectErrorFrame(const CanFrame& error_frame) noexcept {
  broadcastError(error_frame);
}

VirtualCanEndpoint::VirtualCanEndpoint(VirtualCanNetwork& network, CanBusOptions options)
    : network_(&network), options_(std::move(options)) {
  if (options_.receive_capacity == 0) {
    throw std::invalid_argument(network.name() + ": receive_capacity must be > 0");
  }
  ring_.resize(options_.receive_capacity);
}

VirtualCanEndpoint::~VirtualCanEndpoint() {
  if (network_ != nullptr) {
    network_->detach(this);
  }
}

void VirtualCanEndpoint::deliver(const CanFrame& frame) noexcept {
  if (listener_) {
    listener_(frame);
    return;
  }
  if (count_ == ring_.size()) {
    ++dropped_;  // as SocketCAN: the newest frame is lost, the counter says so
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = frame;
  ++count_;
}

CanIoStatus VirtualCanEndpoint::tryReceive(CanFrame& frame) noexcept {
  if (network_ == nullptr) {
    return CanIoStatus::kDown;
  }
  if (count_ == 0) {
    return CanIoStatus::kWouldBlock;
  }
  frame = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --count_;
  return CanIoStatus::kOk;
}

CanIoStatus VirtualCanEndpoint::trySend(const CanFrame& frame) noexcept {
  if (network_ == nullptr) {
    return CanIoStatus::kDown;
  }
  if (frame.isFd() && !options_.fd) {
    return CanIoStatus::kBadFrame;
  }
  return network_->carry(this, frame);
}

bool VirtualCanEndpoint::waitReadable(std::int64_t /*timeout_ns*/) noexcept {
  return count_ > 0;
}

}  // namespace skillsynth::can
