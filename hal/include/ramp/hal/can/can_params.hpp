// CAN wheel-command parameters.
#pragma once

#include <string>

#include "ramp/core/param_schema.hpp"

namespace ramp::hal {

enum class CanTransportKind { kSocketCan, kSeqpacket };
inline constexpr core::ChoiceNames<CanTransportKind, 2> kCanTransportNames{
    {{"socketcan", CanTransportKind::kSocketCan}, {"seqpacket", CanTransportKind::kSeqpacket}}};

enum class CanProtocol { kCia402, kSignals };
inline constexpr core::ChoiceNames<CanProtocol, 2> kCanProtocolNames{
    {{"cia402", CanProtocol::kCia402}, {"signals", CanProtocol::kSignals}}};

struct CanParams {
  CanTransportKind transport = CanTransportKind::kSocketCan;
  std::string interface = "can0";       // SocketCAN
  std::string socket_path = "/tmp/ramp-can.sock";  // seqpacket
  CanProtocol protocol = CanProtocol::kCia402;
  int left_node_id = 1;
  int right_node_id = 2;
  double counts_per_mps = 1000.0;  // drive velocity units per wheel m/s
  double command_timeout_s = 0.25;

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
  }
};

}  // namespace ramp::hal
