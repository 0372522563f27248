#pragma once
// CiA 402 (IEC 61800-7-201) drive profile: the power drive state machine as
// seen from the statusword, the controlword commands that move it, the
// controller's next command towards OPERATION ENABLED, and the drive side of
// the machine (the emulator's).
//
// Constants: CiA 402-2 v4.1, section 6.2 (figure 7: state machine, table 4:
// controlword command coding, table 5/6: statusword state coding) and the
// object dictionary entries of sections 6.3-6.5 and 12.

#include <cstdint>
#include <string_view>

namespace skillsynth::can::cia402 {

// Objects (CiA 402-2: 6040h controlword, 6041h statusword, 605Ah quick stop
// option code, 6060h/6061h modes of operation (display), 6064h position
// actual value, 6071h target torque, 6077h torque actual value, 6078h current
// actual value, 607Ah target position; 6007h abort connection option code).
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kQuickStopOption = 0x605A;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kTorqueActual = 0x6077;
inline constexpr std::uint16_t kCurrentActual = 0x6078;
inline constexpr std::uint16_t kTargetPosition = 0x607A;
// Homing (CiA 402-2 section 12: 607Ch home offset, 6098h homing method).
inline constexpr std::uint16_t kHomeOffset = 0x607C;
inline constexpr std::uint16_t kHomingMethod = 0x6098;

/// Modes of operation (6060h values).
inline constexpr std::int8_t kModeCyclicSyncPosition = 8;
inline constexpr std::int8_t kModeCyclicSyncTorque = 10;
inline constexpr std::int8_t kModeHoming = 6;

/// Homing methods 35 and 37 (CiA 402-2 12.4: the current position is the
/// home position, no motion; 35 is the older number of 37).
inline constexpr std::int8_t kHomingOnCurrentPosition = 37;
inline constexpr std::int8_t kHomingOnCurrentPositionOld = 35;

/// Controlword bit 4 in homing mode: homing operation start (rising edge).
inline constexpr std::uint16_t kCwHomingStart = 0x0010;
/// Statusword bits in homing mode (CiA 402-2 12.2, table 59): 10 target
/// reached, 12 homing attained, 13 homing error.
inline constexpr std::uint16_t kSwTargetReached = 0x0400;
inline constexpr std::uint16_t kSwHomingAttained = 0x1000;
inline constexpr std::uint16_t kSwHomingError = 0x2000;

/// CiA 402 error code "communication: heartbeat / life guard error" class
/// (CiA 301 table 21: 8130h life guard error or heartbeat error).
inline constexpr std::uint16_t kErrorHeartbeat = 0x8130;
/// Generic error, used for injected faults (CiA 301 table 21: 1000h).
inline constexpr std::uint16_t kErrorGeneric = 0x1000;

/// Controlword commands (table 4; bit 7 fault reset acts on its rising edge).
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwDisableOperation = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  ///< a statusword that codes no state
};

inline constexpr DriveState kAllDriveStates[] = {
    DriveState::kNotReadyToSwitchOn,  DriveState::kSwitchOnDisabled,
    DriveState::kReadyToSwitchOn,     DriveState::kSwitchedOn,
    DriveState::kOperationEnabled,    DriveState::kQuickStopActive,
    DriveState::kFaultReactionActive, DriveState::kFault};

[[nodiscard]] std::string_view toString(DriveState state) noexcept;

/// State coded in a statusword (table 5: bits 0-3, 5, 6).
[[nodiscard]] DriveState stateFromStatusword(std::uint16_t statusword) noexcept;
/// The statusword a drive in `state` reports (bits 0-6; bit 4 voltage enabled
/// where the state has power, bit 9 remote set).
[[nodiscard]] std::uint16_t statuswordFor(DriveState state) noexcept;

/// The controller's next controlword towards OPERATION ENABLED (`enable`) or
/// towards SWITCH ON DISABLED (`!enable`). `fault_reset_high` is the fault
/// reset bit sent the previous time: in FAULT the command alternates 0x00 and
/// 0x80, since only the rising edge resets.
[[nodiscard]] std::uint16_t nextControlword(DriveState state, bool enable,
                                            bool fault_reset_high) noexcept;

/// The drive side: applies controlwords and internal events to the state.
/// Quick stop option code 2 is modelled (slow down, then SWITCH ON DISABLED);
/// the emulator completes the slow-down within one SYNC.
class DriveStateMachine {
 public:
  [[nodiscard]] DriveState state() const noexcept { return state_; }
  [[nodiscard]] std::uint16_t statusword() const noexcept { return statuswordFor(state_); }
  /// Power stage energised and following the target (OPERATION ENABLED only).
  [[nodiscard]] bool torqueEnabled() const noexcept {
    return state_ == DriveState::kOperationEnabled;
  }

  /// Initialisation done (transition 1): NOT READY -> SWITCH ON DISABLED.
  void initialised() noexcept;
  /// Applies a received controlword (transitions 2-12, 15, 16).
  void applyControlword(std::uint16_t controlword) noexcept;
  /// A fault occurred (transition 13): any state -> FAULT REACTION ACTIVE.
  void fault() noexcept;
  /// Time passes: FAULT REACTION ACTIVE -> FAULT (14), QUICK STOP ACTIVE ->
  /// SWITCH ON DISABLED when the quick stop is complete (12).
  void settle() noexcept;
  /// Back to NOT READY TO SWITCH ON (NMT reset node).
  void reset() noexcept;

 private:
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  bool last_fault_reset_ = false;
};

}  // namespace skillsynth::can::cia402
