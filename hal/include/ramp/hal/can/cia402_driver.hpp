// CiA 402 wheel drives (two nodes, left and right).
//
// Per node, an explicit state machine:
//   kNmtStart -> kConfigure (the commissioning, cia402_commissioning.hpp: SDO
//   writes and read-backs of 0x1017, 0x1016 sub 1, 0x6007, 0x605A, 0x605B,
//   0x6085, 0x6060; a drive that refuses one stays here, faulted) ->
//   kEnable (controlword 0x06, 0x07, 0x0F following the statusword) -> kRun
//   (target velocity 0x60FF by RPDO1 or SDO every cycle)
// A fault statusword is cleared (controlword 0x80) only as the fault-reset
// policy allows; a quick stop is left through disable voltage; a missing
// heartbeat or a boot-up message restarts the node from kNmtStart.
//
// Over both nodes, the link: ramp beats as NMT master (0x700+master id) so
// the drives stop by themselves when ramp dies; when the link is dead
// (transport closed, ten refused sends in a row, every drive silent) the
// driver is kRecovering and retries (reopen, bring-up) with back-off.
//
// Feedback: statusword in the status TPDO, velocity actual value 0x606C in
// the velocity TPDO (COB-IDs from config), emergencies (0x80+node).
// RPDO1 = controlword (u16) + target velocity (i32), the drives' default.
//
// All public functions but the constructor run on the control thread and
// are noexcept, allocation-free and lock-free; request_fault_reset() may be
// called from any thread.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <memory>

#include "ramp/hal/can/cia402.hpp"
#include "ramp/hal/can/cia402_commissioning.hpp"
#include "ramp/hal/can/cia402_feedback.hpp"
#include "ramp/hal/can/link_recovery.hpp"
#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::hal {

class Cia402WheelDriver final : public WheelCommandSink {
 public:
  enum class Phase : std::uint8_t { kNmtStart, kConfigure, kEnable, kRun };

  // Throws std::invalid_argument for inconsistent params (equal node ids, a
  // consumer heartbeat timeout shorter than two master periods, ...).
  Cia402WheelDriver(const CanParams& params, std::unique_ptr<CanTransport> transport);

  void activate(double now_s) noexcept override;
  void deactivate(double now_s) noexcept override;
  WheelIo read(double now_s, WheelFeedback& out) noexcept override;
  WheelIo write(double left_mps, double right_mps, double now_s,
                WheelStatus& out) noexcept override;
  bool request_fault_reset() noexcept override;

  const WheelCounters& counters() const noexcept override { return counters_; }
  const CanTransportCounters* transport_counters() const noexcept override {
    return &transport_->counters();
  }
  WheelPhase wheel_phase() const noexcept override {
    return wheel_phase_.load(std::memory_order_relaxed);
  }
  Phase phase(int wheel) const noexcept { return nodes_[static_cast<std::size_t>(wheel)].phase; }
  const CanTransport& transport() const noexcept { return *transport_; }

 private:
  struct Node {
    std::uint8_t id = 0;
    Phase phase = Phase::kNmtStart;
    bool have_statusword = false;
    double phase_since_s = -1.0;
    double last_cw_sent_s = -1e9;
    std::uint16_t last_cw = 0;
    bool heartbeat_lost = false;  // heartbeat-loss episode (counted once)
    bool fault_episode = false;   // drive-fault episode (counted once)
    bool quick_stop_episode = false;
    bool refusal_counted = false;  // the policy's "no" counted once per episode
    bool sdo_pending = false;      // one outstanding SDO at a time
    std::uint16_t sdo_index = 0;
    double sdo_sent_s = 0.0;
    DriveFeedback fb;
  };
  void drain(double now_s) noexcept;
  void on_frame(const CanFrame& f, double now_s) noexcept;
  void on_sdo_answer(Node& n, const wire::Sdo& a, double now_s) noexcept;
  void check_liveness(double now_s) noexcept;
  void recover(double now_s) noexcept;
  void restart_nodes(double now_s) noexcept;
  void beat(double now_s) noexcept;
  void step(Node& n, std::int32_t velocity, double now_s, bool& sent) noexcept;
  void configure(Node& n, double now_s) noexcept;
  void enable(Node& n, double now_s) noexcept;
  void handle_fault(Node& n, double now_s) noexcept;
  bool may_reset_fault(Node& n) noexcept;
  bool send(const CanFrame& f) noexcept;
  bool send_sdo(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                double now_s) noexcept;
  bool send_sdo(Node& n, const wire::Sdo& request, double now_s) noexcept;
  int wheel_of(const Node& n) const noexcept { return n.id == nodes_[0].id ? 0 : 1; }
  bool send_controlword(Node& n, std::uint16_t cw, std::int32_t velocity, double now_s) noexcept;
  void enter(Node& n, Phase p, double now_s) noexcept;
  void update_state(WheelFeedback* out, double now_s) noexcept;
  [[nodiscard]] WheelIo io() const noexcept;
  [[nodiscard]] std::uint16_t stale_feedback(double now_s) const noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  Cia402Layout layout_;
  double feedback_counts_per_mps_;
  std::array<Node, 2> nodes_;
  WheelCounters counters_;
  Cia402Commissioning commissioning_{params_, counters_};
  LinkRecovery link_;
  std::atomic<WheelPhase> wheel_phase_{WheelPhase::kInactive};
  std::atomic<bool> reset_requested_{false};
  bool bus_fault_ = false;                  // bus-off now or this cycle (WheelIo::kError)
  std::uint16_t faults_ = kWheelFaultNone;  // WheelFault bits since the last read()
  bool active_ = false;
  bool closed_ = false;            // the transport said so: reopen on recovery
  bool sends_failing_ = false;     // LinkRecovery::kSendFailuresForLoss refusals in a row
  bool reset_now_ = false;         // operator fault reset taken for this write()
  bool heard_while_down_ = false;  // a heartbeat arrived while recovering: retry now
  int automatic_resets_ = 0;
  // The next master heartbeat's deadline, on the period's grid (-inf: the
  // first read() beats and starts the grid).
  double next_master_beat_s_ = -INFINITY;
  std::uint64_t last_bus_errors_ = 0, last_bus_off_ = 0;
  bool bus_off_now_ = false;
};

}  // namespace ramp::hal
