#pragma once
// skillsynth-rt's command line: every option's value (defaults as the program
// documents them) and the option table that fills them (--help's text).

#include <cstdint>
#include <string>
#include <vector>

// CLI11's own namespace, declared so that the run need not include CLI11.
namespace CLI {  // NOLINT(readability-identifier-naming)
class App;
}  // namespace CLI

namespace skillsynth::rt::app {

struct RtArguments {
  std::string robot = "config/gifu_hand.yaml";
  std::string hal = "mock";
  std::string mujoco_model = "config/gifu_hand_mujoco.xml";  // --hal mujoco
  std::string source = "dds";                                // dds | reference
  std::uint32_t domain = 0;                                  // DDS domain of --source dds
  unsigned state_decimation = 1;
  double status_rate_hz = 10.0;
  bool duration_given = false;
  std::string reference = "step";
  std::string interpolation = "hold";
  double duration_s = 5.0;
  std::string report_path;
  std::string histogram_path;
  bool allow_non_rt = false;
  bool free_run = false;
  bool json = false;
  bool auto_enable = false;  // --auto-enable: the built-in reference enables by itself
  int priority = -1;         // -1: from the robot description
  int cpu = -2;              // -2: from the robot description
  double step_rad = 0.2;
  double sine_amplitude_rad = 0.2;
  double sine_hz = 0.5;
  std::uint32_t status_every = 10;
  bool check_config = false;
  bool can_sim = false;
  std::vector<std::string> can_interfaces;
  bool mock_referenced = false;  // --mock-referenced: the bench plant needs no homing
  std::string offsets_path;      // --offsets: skillsynth home --save's file
  bool check_box = false;        // --check-box: check the box, run nothing
  std::string box_root = "/";    // --box-root: where /proc, /sys, /etc, /dev are
  std::string service_user;      // --service-user: whose limits --check-box checks
  std::string security_dir;      // --security: this controller's make-pki folder
  bool allow_insecure = false;   // --allow-insecure: plain DDS beyond loopback
  // Ablation switches (docs/latency.md): each undoes one RT set-up step.
  bool share_rt_cpu = false;               // --share-rt-cpu: other threads may run on the RT CPU
  bool no_memory_lock = false;             // --no-memory-lock: no mlockall, no stack prefault
  bool no_cpu_dma_latency = false;         // --no-cpu-dma-latency: C-states left to the kernel
  std::string setpoint_take = "listener";  // --setpoint-take: comms | listener | thread
  int setpoint_priority = -1;              // --setpoint-priority: -1 = rt priority - 10
  int receive_priority = 0;                // --dds-receive-priority: 0 = Cyclone's default
};

/// Adds every option of skillsynth-rt to `app`, bound to `args`.
void addRtOptions(CLI::App& app, RtArguments& args);

}  // namespace skillsynth::rt::app
