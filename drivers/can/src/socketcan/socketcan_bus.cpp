#include "skillsynth/can/socketcan/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "skillsynth/can/bus_error.hpp"

namespace skillsynth::can {
namespace {

std::string errnoText(int err) {
  return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

[[noreturn]] void refuse(const std::string& interface, const std::string& step, int err) {
  std::string text = "CAN interface " + interface + ": " + step + ": " + errnoText(err);
  if (err == EAFNOSUPPORT) {
    text += "; this kernel has no AF_CAN (load the can and can-raw modules)";
  } else if (err == ENODEV) {
    text += "; no such interface (ip link add dev vcan0 type vcan for a virtual one)";
  }
  throw std::runtime_error(text);
}

}  // namespace

bool socketCanAvailable(std::string* reason) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (reason != nullptr) {
      *reason = "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errnoText(errno);
    }
    return false;
  }
  ::close(fd);
  return true;
}

SocketCanBus::SocketCanBus(const std::string& interface, const CanBusOptions& options)
    : interface_(interface), fd_frames_(options.fd) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw std::runtime_error("CAN interface '" + interface + "': name must be 1.." +
                             std::to_string(IFNAMSIZ - 1) + " characters");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    refuse(interface, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  }
  try {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, interface.c_str(), interface.size() + 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
      refuse(interface, "SIOCGIFINDEX", errno);
    }
    std::vector<can_filter> filters;
    for (const CanFilter& f : options.filters) {
      filters.push_back(can_filter{f.id, f.mask | (CAN_EFF_FLAG | CAN_RTR_FLAG)});
      // Masking EFF and RTR too: an 11-bit filter must not accept a 29-bit id
      // whose low bits match, nor a remote frame.
    }
    if (!filters.empty() &&
        ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
      refuse(interface, "CAN_RAW_FILTER", errno);
    }
    const can_err_mask_t err_mask = options.error_frames ? subscribedErrorClasses() : 0U;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
      refuse(interface, "CAN_RAW_ERR_FILTER", errno);
    }
    if (options.fd) {
      const int on = 1;
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0) {
        refuse(interface, "CAN_RAW_FD_FRAMES", errno);
      }
    }
    const int on = 1;
    if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) {
      refuse(interface, "SO_RXQ_OVFL", errno);
    }
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) < 0) {
      refuse(interface, "SO_TIMESTAMP", errno);
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
      refuse(interface, "bind", errno);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

CanIoStatus SocketCanBus::tryReceive(CanFrame& frame) noexcept {
  canfd_frame raw{};
  iovec iov{&raw, sizeof(raw)};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control_;
  msg.msg_controllen = sizeof(control_);
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      return CanIoStatus::kWouldBlock;
    }
    return errno == ENETDOWN || errno == ENODEV ? CanIoStatus::kDown : CanIoStatus::kError;
  }
  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
    return CanIoStatus::kBadFrame;
  }
  frame = CanFrame{};
  frame.stamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) {
      continue;
    }
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
      frame.stamp_ns = static_cast<std::int64_t>(tv.tv_sec) * 1'000'000'000 +
                       static_cast<std::int64_t>(tv.tv_usec) * 1000;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      // The kernel reports the socket's cumulative drop count with every frame.
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      dropped_ = drops;
    }
  }
  const canid_t id = raw.can_id;
  if ((id & CAN_ERR_FLAG) != 0U) {
    frame.flags = kFlagError;
    frame.id = id & CAN_ERR_MASK;
  } else if ((id & CAN_EFF_FLAG) != 0U) {
    frame.flags = kFlagExtended;
    frame.id = id & CAN_EFF_MASK;
  } else {
    frame.id = id & CAN_SFF_MASK;
  }
  if ((id & CAN_RTR_FLAG) != 0U) {
    frame.flags |= kFlagRemote;
  }
  if (n == static_cast<ssize_t>(CANFD_MTU)) {
    frame.flags |= kFlagFd;
    if ((raw.flags & CANFD_BRS) != 0U) {
      frame.flags |= kFlagBrs;
    }
  }
  const std::uint8_t max_len = frame.isFd() ? kFdMaxLen : kClassicMaxLen;
  frame.len = raw.len > max_len ? max_len : raw.len;
  std::memcpy(frame.data.data(), raw.data, frame.len);
  return CanIoStatus::kOk;
}

CanIoStatus SocketCanBus::trySend(const CanFrame& frame) noexcept {
  if (frame.isError() || (frame.isFd() && !fd_frames_) ||
      frame.len > (frame.isFd() ? kFdMaxLen : kClassicMaxLen)) {
    return CanIoStatus::kBadFrame;
  }
  canfd_frame raw{};
  raw.can_id = frame.id & (frame.isExtended() ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.isExtended()) {
    raw.can_id |= CAN_EFF_FLAG;
  }
  if (frame.isRemote()) {
    raw.can_id |= CAN_RTR_FLAG;
  }
  raw.len = frame.len;
  if (frame.isFd() && (frame.flags & kFlagBrs) != 0) {
    raw.flags = CANFD_BRS;
  }
  std::memcpy(raw.data, frame.data.data(), frame.len);
  const std::size_t size = frame.isFd() ? CANFD_MTU : CAN_MTU;
  const ssize_t n = ::send(fd_, &raw, size, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(size)) {
    return CanIoStatus::kOk;
  }
  if (n < 0) {
    // SocketCAN does not block a full transmit queue on a non-blocking
    // socket: the qdisc answers ENOBUFS (not EAGAIN) when the device queue is
    // full, which is the common case on a saturated or bus-off controller.
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
      return CanIoStatus::kWouldBlock;
    }
    if (errno == ENETDOWN || errno == ENODEV || errno == ENXIO) {
      return CanIoStatus::kDown;
    }
  }
  return CanIoStatus::kError;
}

bool SocketCanBus::waitReadable(std::int64_t timeout_ns) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const auto ms = static_cast<int>((timeout_ns + 999'999) / 1'000'000);
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace skillsynth::can
