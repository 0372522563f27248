#pragma once
// The non-RT party of a ControllerChannels: it feeds setpoints and commands in
// and drains state and status out, on threads of its own. The built-in test
// reference and the DDS comms thread are the two implementations; the RT
// thread knows neither.

namespace skillsynth::rt {

class CommsEndpoint {
 public:
  virtual ~CommsEndpoint() = default;
  /// Starts the endpoint's thread(s). Non-RT; throws with context on failure.
  virtual void start() = 0;
  /// Stops and joins them. Idempotent; never throws.
  virtual void stop() noexcept = 0;
};

}  // namespace skillsynth::rt
