// `ramp top`: a live terminal view of a running ramp over DDS (status, map,
// plan), a few refreshes a second, usable over ssh. q or Ctrl-C quits and
// restores the terminal. --once prints one frame (for scripts and tests).
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"
#include "app/dds/dds_entities.hpp"
#include "app/dds/top_view.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {
namespace {

// The newest sample of one reader, kept in our own memory (Cyclone reuses
// the strings and sequences of a sample it deserialises into).
class Latest {
 public:
  Latest(dds_entity_t reader, const dds_topic_descriptor_t* desc)
      : reader_(reader), desc_(desc), sample_(std::calloc(1, desc->m_size)) {}
  ~Latest() { dds_sample_free(sample_, desc_, DDS_FREE_ALL); }
  Latest(const Latest&) = delete;
  Latest& operator=(const Latest&) = delete;
  void poll() {
    dds_sample_info_t info;
    void* buf[1] = {sample_};
    while (dds_take(reader_, buf, &info, 1, 1) == 1) valid_ = valid_ || info.valid_data;
  }
  template <class T>
  const T* get() const {
    return valid_ ? static_cast<const T*>(sample_) : nullptr;
  }

 private:
  dds_entity_t reader_;
  const dds_topic_descriptor_t* desc_;
  void* sample_;
  bool valid_ = false;
};

// Raw keys without echo while the view runs; restored on every exit path.
class RawTerminal {
 public:
  RawTerminal() : active_(isatty(STDIN_FILENO) == 1 && tcgetattr(STDIN_FILENO, &saved_) == 0) {
    if (!active_) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
    std::fputs("\x1b[?25l", stdout);  // hide the cursor
  }
  ~RawTerminal() {
    if (!active_) return;
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
    std::fputs("\x1b[?25h\n", stdout);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  // Waits up to timeout_ms for a key; true when it was q.
  [[nodiscard]] bool quit_pressed(int timeout_ms) const {
    if (!active_) {  // no terminal (a pipe, /dev/null): only Ctrl-C / SIGTERM quit
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return false;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 && (c == 'q' || c == 'Q');
  }

 private:
  termios saved_{};
  bool active_;
};

}  // namespace

int cmd_top(int argc, char** argv) {
  std::string config;
  double period_s = 0.25, timeout_s = 10.0;
  bool once = false;
  CLI::App app(
      "A live terminal view of a running ramp over DDS (status, map, plan), usable over "
      "ssh; q or Ctrl-C quits. Exit 1 with --once when no status arrived in time.",
      "ramp top");
  setup_command(app);
  app.add_option("--config", config, "configuration whose dds section (domain, topics) is used")
      ->type_name("FILE");
  add_number(app, "--period-s", period_s, kPositive, "seconds between refreshes")->type_name("S");
  app.add_flag("--once", once, "print one frame once a status arrives (for scripts), then exit");
  add_number(app, "--timeout-s", timeout_s, kNonNegative, "how long --once waits for a status")
      ->type_name("S");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  try {
    const Settings s = config.empty() ? default_settings() : load_settings_file(config);
    const char* env = std::getenv("CYCLONEDDS_URI");
    dds::Participant p(s.dds.domain_id, env == nullptr ? "" : env, s.dds.config_uri);
    const dds::QosSpec q{.reliable = true, .transient_local = false, .depth = 1};
    const dds::QosSpec latched{.reliable = true, .transient_local = true, .depth = 1};
    const auto name = [&](const char* n) { return dds::join_topic(s.dds.topic_prefix, n); };
    Latest status(dds::make_reader(p, &ramp_msgs_msg_dds__Status__desc, name("status"), q).entity,
                  &ramp_msgs_msg_dds__Status__desc);
    Latest map(
        dds::make_reader(p, &nav_msgs_msg_dds__OccupancyGrid__desc, name("map"), latched).entity,
        &nav_msgs_msg_dds__OccupancyGrid__desc);
    Latest plan(dds::make_reader(p, &nav_msgs_msg_dds__Path__desc, name("plan"), q).entity,
                &nav_msgs_msg_dds__Path__desc);
    rt::install_shutdown_handlers();
    const auto draw = [&](bool clear) {
      dds::TopFrame f;
      f.status = status.get<ramp_msgs_msg_dds__Status_>();
      f.map = map.get<nav_msgs_msg_dds__OccupancyGrid_>();
      f.plan = plan.get<nav_msgs_msg_dds__Path_>();
      std::string text = clear ? "\x1b[H\x1b[2J" : "";
      for (const auto& line : dds::render_top(f)) text += line + "\n";
      std::fputs(text.c_str(), stdout);
      std::fflush(stdout);
      return f.status != nullptr;
    };
    if (once) {
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
      while (std::chrono::steady_clock::now() < until && !rt::shutdown_requested()) {
        status.poll();
        map.poll();
        plan.poll();
        if (status.get<ramp_msgs_msg_dds__Status_>() != nullptr) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      return draw(false) ? 0 : 1;
    }
    RawTerminal term;
    const int wait_ms = static_cast<int>(period_s * 1000);
    while (!rt::shutdown_requested()) {
      status.poll();
      map.poll();
      plan.poll();
      (void)draw(true);
      if (term.quit_pressed(wait_ms)) break;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp top: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
