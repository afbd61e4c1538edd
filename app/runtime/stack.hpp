// The running robot stack: every thread of `ramp run` and the data between
// them. Construction allocates and may throw (configuration time); after
// start() the control path only passes data through rt mailboxes and rings.
//
//   lidar thread --slices--> mapper thread --map mailbox--> planner thread --> CAN
//                                   ^ pose mailbox (odometry)   ^ goal mailbox
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "app/config/settings.hpp"
#include "app/runtime/control_task.hpp"
#include "ramp/rt/cyclic_thread.hpp"

namespace ramp::app {

class Stack {
 public:
  explicit Stack(const Settings& settings);
  ~Stack();

  void start();
  // Main thread: prints a status line every status_period_s until SIGINT /
  // SIGTERM or duration_s (0: forever). Returns the exit status.
  int run_until_shutdown(double duration_s, double status_period_s);
  void stop();
  [[nodiscard]] std::string status_line() const;
  [[nodiscard]] std::string final_report() const;

  ControlInputs& inputs() noexcept { return inputs_; }

 private:
  Settings settings_;
  rt::SetupMode mode_;
  ControlInputs inputs_;
  std::unique_ptr<ControlTask> control_;
  std::unique_ptr<rt::CyclicThread> control_thread_;
  bool started_ = false;
};

}  // namespace ramp::app
