// An InputGate on fresh channels, the test holding the reader ends the
// mapper and the control cycle would hold.
#pragma once

#include <cstddef>

#include "app/runtime/input_gate.hpp"

namespace ramp::app {

struct GateRig {
  explicit GateRig(const Settings& s, std::size_t history = 256)
      : GateRig(s, make_pose_history(history), rt::make_value<bool>(false),
                rt::make_mailbox<Goal>()) {}

  PoseReader poses;
  rt::ValueReader<bool> static_pose;
  rt::MailboxReader<Goal> goal;
  InputGate gate;

 private:
  GateRig(const Settings& s, rt::Ends<PoseWriter, PoseReader> p, rt::ValueEnds<bool> st,
          rt::MailboxEnds<Goal> g)
      : poses(std::move(p.reader)),
        static_pose(std::move(st.reader)),
        goal(std::move(g.reader)),
        gate(s, std::move(p.writer), std::move(g.writer), std::move(st.writer)) {}
};

}  // namespace ramp::app
