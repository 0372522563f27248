#pragma once
// The way out of skillsynth-rt once the HAL has started, whichever way it is
// (end of run, signal, exception, FAULT): the RT loop's final safe cycle (in
// CyclicExecutive::stop the RT thread writes the safe outputs before it
// ends), then the HAL stopped, and only then may the comms thread and DDS be
// torn down. Runs at most once, from release() or the destructor.

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"

namespace skillsynth::rt::app {

class SafeStop {
 public:
  SafeStop(CyclicExecutive& executive, hal::HardwareInterface& hardware) noexcept
      : executive_(executive), hardware_(hardware) {}
  ~SafeStop() { release(); }
  SafeStop(const SafeStop&) = delete;
  SafeStop& operator=(const SafeStop&) = delete;

  void release() noexcept {
    if (done_) {
      return;
    }
    done_ = true;
    executive_.stop();
    hardware_.stop();
  }

 private:
  CyclicExecutive& executive_;
  hal::HardwareInterface& hardware_;
  bool done_ = false;
};

}  // namespace skillsynth::rt::app
