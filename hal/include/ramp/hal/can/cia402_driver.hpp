// CiA 402 wheel drives (two nodes, left and right) as an explicit state
// machine per node:
//   kNmtStart -> kSetMode (SDO 0x1017 heartbeat period, SDO 0x6060 mode) -> kEnable (controlword
//   0x06, 0x07, 0x0F following the statusword in TPDO1) -> kRun (target velocity 0x60FF by RPDO1 or
//   SDO every cycle)
// A fault statusword sends a fault reset (0x80) and goes back to kEnable; a
// missing heartbeat or a boot-up message restarts from kNmtStart.
// Assumes the drives' default PDO mapping: TPDO1 = statusword,
// RPDO1 = controlword (u16) + target velocity (i32).
#pragma once

#include <array>
#include <memory>

#include "ramp/hal/can/cia402.hpp"
#include "ramp/hal/can/wheel_command.hpp"

namespace ramp::hal {

class Cia402WheelDriver final : public WheelCommandSink {
 public:
  enum class Phase : std::uint8_t { kNmtStart, kSetMode, kEnable, kRun };

  Cia402WheelDriver(const CanParams& params, std::unique_ptr<CanTransport> transport);
  WheelStatus command(double left_mps, double right_mps, double now_s) noexcept override;
  void stop(double now_s) noexcept override;
  const WheelCounters& counters() const noexcept override { return counters_; }
  WheelState state() const noexcept override { return state_; }
  Phase phase(int wheel) const noexcept { return nodes_[wheel].phase; }
  const CanTransport& transport() const noexcept { return *transport_; }

 private:
  struct Node {
    std::uint8_t id = 0;
    Phase phase = Phase::kNmtStart;
    std::uint16_t statusword = 0;
    bool have_statusword = false;
    double phase_since_s = -1.0;
    double last_heartbeat_s = -1.0;
    double last_cw_sent_s = -1e9;
    std::uint16_t last_cw = 0;
    bool heartbeat_configured = false;  // 0x1017 written (or refused)
    bool faulted = false;               // heartbeat lost / drive fault episode (counted once)
    // One outstanding SDO at a time.
    bool sdo_pending = false;
    std::uint16_t sdo_index = 0;
    double sdo_sent_s = 0.0;
  };
  void drain(double now_s) noexcept;
  void on_frame(const CanFrame& f, double now_s) noexcept;
  void step(Node& n, std::int32_t velocity, double now_s, bool& sent) noexcept;
  bool send(const CanFrame& f) noexcept;
  bool send_sdo(Node& n, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                double now_s) noexcept;
  bool send_controlword(Node& n, std::uint16_t cw, std::int32_t velocity, double now_s) noexcept;
  void enter(Node& n, Phase p, double now_s) noexcept;

  CanParams params_;
  std::unique_ptr<CanTransport> transport_;
  std::array<Node, 2> nodes_;
  WheelCounters counters_;
  WheelState state_ = WheelState::kStarting;
  bool closed_ = false;
  std::uint64_t last_bus_errors_ = 0, last_bus_off_ = 0;
  bool bus_off_now_ = false;
};

}  // namespace ramp::hal
