// Fake motor controllers on the far side of a CAN transport, for tests, the
// simulator and benches: two CiA 402 drives, or a signal-layout controller.
// step() is called by the test (or the simulator's thread) to process the
// frames that arrived and to send statuswords, measured velocities and
// heartbeats. The CiA 402 fake consumes the master's heartbeat as configured
// by the host (0x1016 sub 1) and, when it is lost, reacts as 0x6007 says
// (quick stop, disable voltage or fault), as real drives do.
// The stop behaviour objects are stored, read back (SDO upload) and acted on
// as CiA 402 says: a quick stop (controlword or 0x6007) follows 0x605A, at
// the quick stop deceleration 0x6085 (the slow down ramp 0x6084 for its
// slow-down codes; the current and voltage limit codes at 0x6085 too); a
// Shutdown while enabled follows 0x605B. Out-of-range values are refused with
// SDO abort 0x06090030 (value range exceeded).
// Fault injection: silence (no answers), drive fault with an emergency,
// dropped frames, error frames, missing velocity TPDOs, an object refused or
// read back with another value.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "ramp/hal/can/can_params.hpp"
#include "ramp/hal/can/can_transport.hpp"
#include "ramp/hal/can/cia402.hpp"

namespace ramp::hal {

// One object of one drive (wheel -1: both) that misbehaves; index 0: none.
struct FakeObjectFault {
  std::uint16_t index = 0;
  int wheel = -1;
  [[nodiscard]] bool hits(std::uint16_t i, int w) const noexcept {
    return index != 0 && i == index && (wheel < 0 || wheel == w);
  }
};

struct FakeFaults {
  bool silent = false;       // receive, but never answer (no SDO acks, TPDOs, heartbeats)
  int drop_every = 0;        // drop every n-th received frame (0: none)
  bool reject_sdo = false;   // answer every SDO with an abort
  bool no_velocity = false;  // send no velocity actual value TPDOs
  FakeObjectFault refuse;    // its SDO download is aborted (value range exceeded)
  FakeObjectFault misread;   // its SDO upload answers the stored value + 1
};

class FakeCia402Drives {
 public:
  FakeCia402Drives(const CanParams& params, std::unique_ptr<CanTransport> transport);
  // Handles received frames, then sends TPDO1 / heartbeats due at now_s.
  void step(double now_s) noexcept;
  // Drive goes to Fault and sends an emergency with error_code.
  void inject_fault(int wheel, std::uint16_t error_code = 0x2310) noexcept;
  void reboot(int wheel) noexcept;  // boot-up message, back to pre-operational
  // Velocity actual value 0x606C from now on, in drive units (a simulator's
  // measured wheel speed); until called, the drive reports its target.
  void set_velocity_actual(int wheel, std::int32_t counts) noexcept;
  void send_error_frame(bool bus_off) noexcept;
  // Any frame onto the bus, as another node would send it (a second NMT
  // master's heartbeat, a drive's heartbeat in another NMT state).
  void send_frame(const CanFrame& f) noexcept { (void)transport_->send(f); }
  FakeFaults& faults() noexcept { return faults_; }

  static constexpr std::uint32_t kFactoryDecel = 100000;  // velocity units / s
  struct Drive {
    std::uint8_t id = 0;
    bool nmt_operational = false;
    cia402::DriveState state = cia402::DriveState::kSwitchOnDisabled;
    std::uint16_t last_controlword = 0;
    int mode = 0;
    std::int32_t target_velocity = 0;  // as applied (0 unless Operation Enabled)
    bool measured = false;             // velocity_actual set by the owner
    std::int32_t velocity_actual = 0;
    double last_command_s = -1.0;
    std::uint64_t velocity_frames = 0;
    bool boot_pending = false;
    std::uint32_t consumer_entry = 0;  // 0x1016 sub 1: (producer node << 16) | timeout ms
    int abort_option = 1;              // 0x6007 (factory default: fault)
    int quick_stop_option = 2;         // 0x605A (factory default: quick stop ramp)
    int shutdown_option = 0;           // 0x605B (factory default: disable drive function)
    std::uint32_t quick_stop_decel = kFactoryDecel;  // 0x6085, velocity units / s
    std::uint32_t profile_decel = kFactoryDecel;     // 0x6084 (the slow down ramp)
    // Velocity demand value 0x606B: what the regulator follows. The target
    // while enabled; on a stop it ramps to 0 at stop_decel (stopping), or
    // drops to 0 at once where the power stage is switched off (coasting).
    std::int32_t demand_velocity = 0;
    bool stopping = false;
    std::uint32_t stop_decel = 0;
    double last_master_beat_s = -1.0;  // monitoring starts with the first beat (CiA 301)
    bool master_lost = false;
    std::uint64_t master_loss_reactions = 0;
  };
  const Drive& drive(int wheel) const noexcept { return drives_[wheel]; }
  std::uint64_t frames_received() const noexcept { return received_; }
  std::uint64_t frames_dropped() const noexcept { return dropped_; }
  std::uint64_t watchdog_stops() const noexcept { return watchdog_stops_; }
  double heartbeat_period_s() const noexcept { return heartbeat_period_s_; }

 private:
  void handle(const CanFrame& f, double now_s) noexcept;
  void controlword(Drive& d, std::uint16_t cw) noexcept;
  void start_stop(Drive& d, std::uint32_t decel) noexcept;
  void quick_stop(Drive& d) noexcept;
  void ramp(Drive& d, double dt_s) noexcept;
  void on_sdo(Drive& d, const CanFrame& f, double now_s) noexcept;
  std::uint32_t sdo_write(Drive& d, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                          double now_s) noexcept;
  std::uint32_t sdo_read(const Drive& d, std::uint16_t index, std::uint8_t sub,
                         std::uint32_t& value, int& bytes) const noexcept;
  [[nodiscard]] int wheel_of(const Drive& d) const noexcept { return &d == &drives_[0] ? 0 : 1; }
  void send_status(const Drive& d) noexcept;
  void send_velocity(const Drive& d) noexcept;
  void send_emergency(const Drive& d, std::uint16_t code) noexcept;
  static std::int32_t actual_of(const Drive& d) noexcept;
  void watch_master(Drive& d, double now_s) noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  std::array<Drive, 2> drives_;
  FakeFaults faults_;
  std::uint64_t received_ = 0, dropped_ = 0, watchdog_stops_ = 0;
  double last_heartbeat_s_ = -1e9, last_tpdo_s_ = -1e9, last_step_s_ = -1.0;
  double heartbeat_period_s_ = 0.0;  // 0x1017 as written by the host
};

class FakeSignalController {
 public:
  FakeSignalController(const CanParams& params, std::unique_ptr<CanTransport> transport);
  void step(double now_s) noexcept;
  FakeFaults& faults() noexcept { return faults_; }
  void send_error_frame(bool bus_off) noexcept;
  // Last decoded wheel speeds in drive units (raw * scale + offset).
  double left_units() const noexcept { return left_; }
  double right_units() const noexcept { return right_; }
  std::uint64_t frames() const noexcept { return frames_; }

 private:
  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  FakeFaults faults_;
  double left_ = 0, right_ = 0;
  std::uint64_t frames_ = 0, received_ = 0;
};

}  // namespace ramp::hal
