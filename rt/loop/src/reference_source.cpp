#include "skillsynth/rt/reference_source.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "skillsynth/base/monotonic_clock.hpp"

namespace skillsynth::rt {
namespace {

using base::kNsPerS;
using base::monotonicNs;

}  // namespace

ReferenceGenerator::ReferenceGenerator(const hal::RobotConfig& config,
                                       const ReferenceOptions& options)
    : options_(options) {
  if (config.actuators.size() > hal::kMaxJoints) {
    throw std::invalid_argument("reference: more than kMaxJoints actuators");
  }
  if (!(options.rate_hz > 0.0) || !(options.frequency_hz >= 0.0) || !(options.step_at_s >= 0.0) ||
      !std::isfinite(options.step_rad) || !std::isfinite(options.amplitude_rad)) {
    throw std::invalid_argument(
        "reference: rate, frequency, step time must be positive and finite");
  }
  joint_count_ = static_cast<std::uint32_t>(config.actuators.size());
  // The reference spans [base + low, base + high] around base; put the base
  // as close to 0 (the power-on pose) as the limits allow.
  const double excursion =
      options.kind == ReferenceKind::kStep ? options.step_rad : std::fabs(options.amplitude_rad);
  const double low = options.kind == ReferenceKind::kStep ? std::min(0.0, excursion) : -excursion;
  const double high = options.kind == ReferenceKind::kStep ? std::max(0.0, excursion) : excursion;
  for (std::uint32_t j = 0; j < joint_count_; ++j) {
    const hal::LimitsConfig& lim = config.actuators[j].limits;
    const double lo = lim.position_min_rad + options.limit_margin_rad - low;
    const double hi = lim.position_max_rad - options.limit_margin_rad - high;
    if (lo > hi) {
      throw std::invalid_argument("reference: a " + std::to_string(high - low) +
                                  " rad excursion does not fit the position limits of " +
                                  config.actuators[j].name);
    }
    base_rad_[j] = std::clamp(0.0, lo, hi);
  }
}

double ReferenceGenerator::positionRad(std::uint32_t j, std::int64_t t_ns) const noexcept {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  if (options_.kind == ReferenceKind::kStep) {
    return base_rad_[j] + (t_s >= options_.step_at_s ? options_.step_rad : 0.0);
  }
  const double w = 2.0 * std::numbers::pi * options_.frequency_hz;
  return base_rad_[j] + options_.amplitude_rad * std::sin(w * t_s);
}

void ReferenceGenerator::fill(std::int64_t t_ns, Setpoint& out) const noexcept {
  out.mode = SetpointMode::kPosition;
  out.joint_count = joint_count_;
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const double w = 2.0 * std::numbers::pi * options_.frequency_hz;
  for (std::uint32_t j = 0; j < joint_count_; ++j) {
    out.position_rad[j] = positionRad(j, t_ns);
    out.velocity_rad_s[j] = options_.kind == ReferenceKind::kSine
                                ? options_.amplitude_rad * w * std::cos(w * t_s)
                                : 0.0;
    out.feedforward_a[j] = 0.0;
  }
}

ReferenceSource::ReferenceSource(const hal::RobotConfig& config, const ReferenceOptions& options,
                                 ControllerChannels& channels)
    : generator_(config, options),
      limits_(setpointLimitsFrom(config)),
      channels_(channels),
      interval_ns_(static_cast<std::int64_t>(std::llround(1e9 / options.rate_hz))) {}

ReferenceSource::~ReferenceSource() {
  stop();
}

void ReferenceSource::start() {
  if (thread_.joinable()) {
    return;
  }
  stop_.store(false);
  thread_ = std::thread([this] { threadMain(); });
}

void ReferenceSource::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) {
    thread_.join();
  }
}

void ReferenceSource::beforeCycleHook(void* context, std::uint64_t /*cycle*/,
                                      std::int64_t now_ns) noexcept {
  static_cast<ReferenceSource*>(context)->pollFromLoop(now_ns);
}

void ReferenceSource::pollFromLoop(std::int64_t now_ns) noexcept {
  // Enable once the supervisor has left INIT: an enable sent in INIT could be
  // refused, and the operator's procedure is the same (wait for DISABLED).
  // A joint not referenced yet: home first (once), enable when the homing
  // has brought the supervisor back to DISABLED with every joint referenced.
  if (generator_.options().auto_enable && channels_.status.read(status_) &&
      !enable_sent_.load(std::memory_order_relaxed) && status_.state == SafetyState::kDisabled) {
    const std::uint32_t n = generator_.jointCount();
    const std::uint32_t all = n >= 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << n) - 1U;
    const bool referenced = (status_.referenced_mask & all) == all;
    const bool homed_before = home_sent_.load(std::memory_order_relaxed);
    if (!referenced && !homed_before) {
      if (channels_.commands.tryPush(Command{CommandKind::kHome, 1, 0})) {
        home_sent_.store(true, std::memory_order_relaxed);
      }
    } else if (referenced &&
               channels_.commands.tryPush(Command{CommandKind::kEnable, homed_before ? 2U : 1U})) {
      enable_sent_.store(true, std::memory_order_relaxed);
    }
  }
  if (!started_stream_) {
    started_stream_ = true;
    stream_start_ns_ = now_ns;
    next_send_ns_ = now_ns;
  }
  if (now_ns >= next_send_ns_) {
    generator_.fill(now_ns - stream_start_ns_, setpoint_);
    setpoint_.sequence = sequence_ + 1;
    setpoint_.stamp_ns = now_ns;
    if (validateSetpoint(setpoint_, limits_, sequence_) == SetpointVerdict::kOk) {
      channels_.setpoints.write(setpoint_);
      sequence_ = setpoint_.sequence;
      sent_.fetch_add(1, std::memory_order_relaxed);
    } else {
      rejected_.fetch_add(1, std::memory_order_relaxed);
    }
    while (next_send_ns_ <= now_ns) {
      next_send_ns_ += interval_ns_;
    }
  }
  std::uint64_t drained = 0;
  while (channels_.states.tryPop(drained_sample_)) {
    ++drained;
  }
  drained_.fetch_add(drained, std::memory_order_relaxed);
}

void ReferenceSource::threadMain() noexcept {
  std::int64_t wake_ns = monotonicNs();
  while (!stop_.load(std::memory_order_relaxed)) {
    pollFromLoop(monotonicNs());
    wake_ns += interval_ns_;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wake_ns / kNsPerS);
    ts.tv_nsec = static_cast<long>(wake_ns % kNsPerS);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
}

}  // namespace skillsynth::rt
