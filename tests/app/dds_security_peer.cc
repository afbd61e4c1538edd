// One DDS participant under one DDS Security identity, in its own process:
// Cyclone 0.10 applies the permissions of a process's first secure
// participant to every later one in the same domain, so each identity of
// test_dds_security runs as one of these.
//
//   dds_security_peer DOMAIN URI IDENTITY_CA CERT KEY PERMISSIONS_CA GOVERNANCE
//                     PERMISSIONS [goal_pose X_M] [odom X_M]
//
// Makes a goal_pose writer (a PoseStamped at x X_M) and / or an odom writer
// (an Odometry at x X_M); the six files all "" is a participant without
// security. Each stdin line "STAMP_S" publishes once on each
// (odometry stamped STAMP_S). On end of input prints one line per writer,
//   writer goal_pose: matched N      or   writer goal_pose: refused (why)
// and exits 0 (1: the participant itself was refused, with why).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/dds/dds_entities.hpp"
#include "app/dds/ros_convert.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"

namespace {

using ramp::app::DdsSecurityParams;
using namespace ramp::app::dds;

struct Writer {
  std::string topic;
  double x_m = 0.0;
  std::optional<Endpoint> ep;
  std::string refused;
};

void publish(const Writer& w, double stamp_s) {
  char odom_frame[] = "odom", base_frame[] = "base_link";
  if (w.topic == "odom") {
    nav_msgs_msg_dds__Odometry_ o{};
    o.header.stamp = to_time(stamp_s);
    o.header.frame_id = odom_frame;
    o.child_frame_id = base_frame;
    o.pose.pose.position = {w.x_m, 0.0, 0.0};
    o.pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
    (void)dds_write(w.ep->entity, &o);
  } else {
    geometry_msgs_msg_dds__PoseStamped_ g{};
    g.header.frame_id = odom_frame;
    g.pose.position = {w.x_m, 0.0, 0.0};
    g.pose.orientation = {0.0, 0.0, 0.0, 1.0};
    (void)dds_write(w.ep->entity, &g);
  }
}

Writer make(const Participant& p, const std::string& topic, double x_m) {
  const QosSpec q{.reliable = true, .transient_local = false, .depth = 10};
  Writer w{topic, x_m, std::nullopt, ""};
  try {
    w.ep = make_writer(p,
                       topic == "odom" ? &nav_msgs_msg_dds__Odometry__desc
                                       : &geometry_msgs_msg_dds__PoseStamped__desc,
                       topic, q);
  } catch (const DdsError& e) {
    w.refused = e.what();
  }
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 9 || (argc - 9) % 2 != 0) {
    std::fprintf(stderr,
                 "usage: dds_security_peer DOMAIN URI <six files> [goal_pose X] [odom X]\n");
    return 2;
  }
  DdsSecurityParams sec;
  for (std::size_t i = 0; i < DdsSecurityParams::kFiles.size(); ++i) {
    sec.*DdsSecurityParams::kFiles[i].path = argv[3 + i];
  }
  try {
    const Participant p(std::atoi(argv[1]), argv[2], "", sec);
    std::vector<Writer> writers;
    for (int i = 9; i + 1 < argc; i += 2)
      writers.push_back(make(p, argv[i], std::atof(argv[i + 1])));
    for (std::string line; std::getline(std::cin, line);) {
      for (const auto& w : writers) {
        if (w.ep) publish(w, std::atof(line.c_str()));
      }
    }
    for (const auto& w : writers) {
      if (!w.ep) {
        std::printf("writer %s: refused (%s)\n", w.topic.c_str(), w.refused.c_str());
        continue;
      }
      dds_publication_matched_status_t m{};
      (void)dds_get_publication_matched_status(w.ep->entity, &m);
      std::printf("writer %s: matched %u\n", w.topic.c_str(), m.total_count);
    }
  } catch (const std::exception& e) {
    std::printf("participant refused: %s\n", e.what());
    return 1;
  }
  return 0;
}
