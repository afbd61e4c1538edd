// CAN wheel-command parameters.
#pragma once

#include <string>
#include <vector>

#include "ramp/core/param_schema.hpp"

namespace ramp::hal {

enum class CanTransportKind { kSocketCan, kSeqpacket };
inline constexpr core::ChoiceNames<CanTransportKind, 2> kCanTransportNames{
    {{"socketcan", CanTransportKind::kSocketCan}, {"seqpacket", CanTransportKind::kSeqpacket}}};

enum class CanProtocol { kCia402, kSignals };
inline constexpr core::ChoiceNames<CanProtocol, 2> kCanProtocolNames{
    {{"cia402", CanProtocol::kCia402}, {"signals", CanProtocol::kSignals}}};

// CiA 402 modes of operation (object 0x6060).
enum class Cia402Mode { kProfileVelocity = 3, kCyclicSyncVelocity = 9 };
inline constexpr core::ChoiceNames<Cia402Mode, 2> kCia402ModeNames{
    {{"profile_velocity", Cia402Mode::kProfileVelocity},
     {"cyclic_sync_velocity", Cia402Mode::kCyclicSyncVelocity}}};

// How the target velocity (0x60FF) reaches the drive.
enum class Cia402Channel { kRpdo, kSdo };
inline constexpr core::ChoiceNames<Cia402Channel, 2> kCia402ChannelNames{
    {{"rpdo", Cia402Channel::kRpdo}, {"sdo", Cia402Channel::kSdo}}};

// What a drive does when it loses the master's heartbeat (object 0x6007,
// abort connection option code). kNone leaves the drive's own setting.
enum class AbortConnectionOption { kNone = 0, kFault = 1, kDisableVoltage = 2, kQuickStop = 3 };
inline constexpr core::ChoiceNames<AbortConnectionOption, 4> kAbortConnectionNames{
    {{"none", AbortConnectionOption::kNone},
     {"fault", AbortConnectionOption::kFault},
     {"disable_voltage", AbortConnectionOption::kDisableVoltage},
     {"quick_stop", AbortConnectionOption::kQuickStop}}};

// What a drive does on the controlword's quick stop command (object 0x605A,
// CiA 402 quick stop option code): disable the power stage at once, or slow
// down on the slow down ramp (0x6084), the quick stop ramp (0x6085), the
// current or the voltage limit, then switch on disabled (or, the _stay codes,
// stay in quick stop active).
enum class QuickStopOption {
  kDisable = 0,
  kSlowDownRamp = 1,
  kQuickStopRamp = 2,
  kCurrentLimit = 3,
  kVoltageLimit = 4,
  kSlowDownRampStay = 5,
  kQuickStopRampStay = 6,
  kCurrentLimitStay = 7,
  kVoltageLimitStay = 8
};
inline constexpr core::ChoiceNames<QuickStopOption, 9> kQuickStopOptionNames{
    {{"disable", QuickStopOption::kDisable},
     {"slow_down_ramp", QuickStopOption::kSlowDownRamp},
     {"quick_stop_ramp", QuickStopOption::kQuickStopRamp},
     {"current_limit", QuickStopOption::kCurrentLimit},
     {"voltage_limit", QuickStopOption::kVoltageLimit},
     {"slow_down_ramp_stay", QuickStopOption::kSlowDownRampStay},
     {"quick_stop_ramp_stay", QuickStopOption::kQuickStopRampStay},
     {"current_limit_stay", QuickStopOption::kCurrentLimitStay},
     {"voltage_limit_stay", QuickStopOption::kVoltageLimitStay}}};

// What a drive does on the controlword's Shutdown command from operation
// enabled (object 0x605B, CiA 402 shutdown option code).
enum class ShutdownOption { kDisable = 0, kSlowDownRamp = 1 };
inline constexpr core::ChoiceNames<ShutdownOption, 2> kShutdownOptionNames{
    {{"disable", ShutdownOption::kDisable}, {"slow_down_ramp", ShutdownOption::kSlowDownRamp}}};

// Who clears a drive fault (controlword 0x80): nobody (restart ramp), the
// operator (request_fault_reset()), or the driver itself a limited number of
// times per run.
enum class FaultResetPolicy { kNever, kOperator, kAutomatic };
inline constexpr core::ChoiceNames<FaultResetPolicy, 3> kFaultResetNames{
    {{"never", FaultResetPolicy::kNever},
     {"operator", FaultResetPolicy::kOperator},
     {"automatic", FaultResetPolicy::kAutomatic}}};

// One wheel's speed as a DBC-style signal: raw = (speed_units - offset) / scale,
// speed_units = wheel m/s * counts_per_mps.
struct CanSignal {
  int can_id = 0x100;
  bool extended = false;  // 29-bit identifier
  int start_bit = 0;      // DBC start bit (Intel: LSB; Motorola: MSB, DBC numbering)
  int length_bits = 16;
  bool big_endian = false;  // Motorola byte order
  bool is_signed = true;
  double scale = 1.0;
  double offset = 0.0;
  int dlc = 8;  // frame length in bytes

  template <class V>
  void visit(V& v) {
    v.value("can_id", can_id, 0, 0x1FFFFFFF, "", "frame identifier");
    v.value("extended", extended, 0, 1, "", "29-bit identifier");
    v.value("start_bit", start_bit, 0, 63, "bit", "DBC start bit");
    v.value("length_bits", length_bits, 1, 32, "bit", "signal length");
    v.value("big_endian", big_endian, 0, 1, "", "Motorola byte order (DBC @0)");
    v.value("is_signed", is_signed, 0, 1, "", "two's complement raw value");
    v.value("scale", scale, -1e9, 1e9, "", "physical = raw * scale + offset");
    v.value("offset", offset, -1e9, 1e9, "", "physical = raw * scale + offset");
    v.value("dlc", dlc, 1, 8, "B", "frame length");
  }
};

struct CanParams {
  CanTransportKind transport = CanTransportKind::kSocketCan;
  std::string interface = "can0";                  // SocketCAN
  std::string socket_path = "/tmp/ramp-can.sock";  // seqpacket
  CanProtocol protocol = CanProtocol::kCia402;
  int left_node_id = 1;
  int right_node_id = 2;
  double counts_per_mps = 1000.0;  // drive velocity units per wheel m/s
  double command_timeout_s = 0.25;
  double max_wheel_mps = 5.0;  // commands beyond are clamped (counted)
  bool invert_left = false;    // mirrored motor mounting
  bool invert_right = false;
  // CiA 402
  Cia402Mode cia402_mode = Cia402Mode::kProfileVelocity;
  Cia402Channel velocity_channel = Cia402Channel::kRpdo;
  double heartbeat_timeout_s = 0.5;  // drive heartbeat (0x700+node) missing this long: fault
  double sdo_timeout_s = 0.1;        // SDO answer missing this long: retry
  double state_retry_s = 0.1;        // resend the controlword if the state does not change
  // CiA 402 feedback: statusword in TPDO (status base + node), velocity
  // actual value 0x606C (int32) in TPDO (velocity base + node) at an offset.
  int tpdo_status_base = 0x180;
  int tpdo_velocity_base = 0x280;
  int tpdo_velocity_offset_B = 0;
  double feedback_counts_per_mps = 0.0;  // 0: same as counts_per_mps
  double feedback_timeout_s = 0.2;       // measured velocity older than this is stale
  // Drives stop on their own when ramp dies: ramp beats as NMT master, each
  // drive consumes that heartbeat (0x1016 sub 1) and on loss takes 0x6007.
  int master_node_id = 127;
  double master_heartbeat_period_s = 0.05;     // 0: no master heartbeat
  double consumer_heartbeat_timeout_s = 0.25;  // written to 0x1016 sub 1 (0: not configured)
  AbortConnectionOption abort_connection_option = AbortConnectionOption::kQuickStop;
  // The drives' own stop behaviour, commissioned and read back at bring-up.
  QuickStopOption quick_stop_option = QuickStopOption::kQuickStopRamp;  // 0x605A
  ShutdownOption shutdown_option = ShutdownOption::kSlowDownRamp;       // 0x605B
  // 0x6085 as a rim deceleration; the drive gets it in its own units,
  // counts_per_mps * this per second (velocity units per s).
  double quick_stop_decel_mps2 = 3.0;
  // Commissioned objects a drive may refuse or read back differently and
  // still be enabled (names: cia402_commissioning.hpp).
  std::vector<std::string> optional_objects;
  FaultResetPolicy fault_reset = FaultResetPolicy::kAutomatic;
  int fault_reset_max = 3;  // automatic resets per run, then the fault stays
  // A dead link (transport closed, sends failing, every drive silent) is
  // retried with exponential back-off between these bounds.
  double recovery_backoff_min_s = 0.2;
  double recovery_backoff_max_s = 5.0;
  // Generic signal layout
  CanSignal left_signal;
  CanSignal right_signal{0x101};

  template <class V>
  void visit(V& v) {
    v.choice("transport", transport, kCanTransportNames, "how frames reach the bus");
    v.text("interface", interface, "SocketCAN interface (transport socketcan)");
    v.text("socket_path", socket_path, "UNIX seqpacket socket path (transport seqpacket)");
    v.choice("protocol", protocol, kCanProtocolNames, "wheel command protocol");
    v.value("left_node_id", left_node_id, 1, 127, "", "CANopen node id of the left drive");
    v.value("right_node_id", right_node_id, 1, 127, "", "CANopen node id of the right drive");
    v.value("counts_per_mps", counts_per_mps, 1e-6, 1e9, "1/(m/s)", "drive units per wheel m/s");
    v.value("command_timeout_s", command_timeout_s, 0.01, 5.0, "s",
            "drives stop if no command arrives for this long");
    v.value("max_wheel_mps", max_wheel_mps, 0.0, 50.0, "m/s", "commands beyond are clamped");
    v.value("invert_left", invert_left, 0, 1, "", "negate the left wheel command");
    v.value("invert_right", invert_right, 0, 1, "", "negate the right wheel command");
    v.choice("cia402_mode", cia402_mode, kCia402ModeNames, "CiA 402 mode of operation (0x6060)");
    v.choice("velocity_channel", velocity_channel, kCia402ChannelNames,
             "target velocity 0x60FF by RPDO (0x200+node) or expedited SDO");
    v.value("heartbeat_timeout_s", heartbeat_timeout_s, 0.0, 10.0, "s",
            "drive heartbeat missing this long: fault (0 off)");
    v.value("sdo_timeout_s", sdo_timeout_s, 0.001, 5.0, "s", "SDO answer missing: retry");
    v.value("state_retry_s", state_retry_s, 0.001, 5.0, "s",
            "resend NMT / controlword if the drive state does not change");
    v.value("tpdo_status_base", tpdo_status_base, 0x180, 0x57F, "",
            "statusword TPDO COB-ID minus node id (TPDO1 0x180 = 384)");
    v.value("tpdo_velocity_base", tpdo_velocity_base, 0x180, 0x57F, "",
            "velocity actual value 0x606C TPDO COB-ID minus node id (TPDO2 0x280 = 640)");
    v.value("tpdo_velocity_offset_B", tpdo_velocity_offset_B, 0, 4, "B",
            "byte offset of the int32 velocity in its TPDO");
    v.value("feedback_counts_per_mps", feedback_counts_per_mps, 0.0, 1e9, "1/(m/s)",
            "drive velocity feedback units per wheel m/s (0: counts_per_mps)");
    v.value("feedback_timeout_s", feedback_timeout_s, 0.001, 5.0, "s",
            "measured wheel velocity older than this is stale");
    v.value("master_node_id", master_node_id, 1, 127, "",
            "ramp's node id as NMT master (its heartbeat is 0x700+id)");
    v.value("master_heartbeat_period_s", master_heartbeat_period_s, 0.0, 10.0, "s",
            "ramp's heartbeat period (0 off)");
    v.value("consumer_heartbeat_timeout_s", consumer_heartbeat_timeout_s, 0.0, 60.0, "s",
            "drives act on 0x6007 when ramp's heartbeat is missing this long (0x1016; 0 off)");
    v.choice("abort_connection_option", abort_connection_option, kAbortConnectionNames,
             "drive reaction to a lost master heartbeat (0x6007)");
    v.choice("quick_stop_option", quick_stop_option, kQuickStopOptionNames,
             "drive reaction to the controlword's quick stop (0x605A)");
    v.choice("shutdown_option", shutdown_option, kShutdownOptionNames,
             "drive reaction to Shutdown while enabled (0x605B)");
    v.value("quick_stop_decel_mps2", quick_stop_decel_mps2, 0.1, 20.0, "m/s^2",
            "the drives' quick stop deceleration (0x6085, sent as counts_per_mps * this)");
    v.text_list("optional_objects", optional_objects,
                "commissioned objects a drive may refuse and still be enabled: "
                "consumer_heartbeat, abort_connection, quick_stop_option, shutdown_option, "
                "quick_stop_decel");
    v.choice("fault_reset", fault_reset, kFaultResetNames, "who clears a drive fault");
    v.value("fault_reset_max", fault_reset_max, 0, 1000, "",
            "automatic fault resets per run before the fault stays");
    v.value("recovery_backoff_min_s", recovery_backoff_min_s, 0.01, 60.0, "s",
            "first retry of a dead CAN link");
    v.value("recovery_backoff_max_s", recovery_backoff_max_s, 0.01, 600.0, "s",
            "longest wait between retries of a dead CAN link");
    v.section("left_signal", left_signal);
    v.section("right_signal", right_signal);
  }
};

}  // namespace ramp::hal
