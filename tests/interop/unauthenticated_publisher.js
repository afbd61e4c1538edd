#!/usr/bin/env node
// A participant without DDS Security (@foxglove/ros2 and @foxglove/rtps, an
// independent RTPS implementation) against a ramp that requires it
// (tests/app/test_dds_security.cc runs both): publishes a goal (x 30 m) on
// /goal_pose and odometry (x 4 m) on /odom every 100 ms and subscribes to
// /ramp/status, then prints what it matched and received:
//   unauthenticated: participants P, goal_pose readers N, odom readers N, statuses N
// P counts the participants it heard announce themselves (ramp's among
// them: participant discovery is in the clear). The governance refuses
// unauthenticated participants, so the other three stay 0 and ramp never
// takes either input (the C++ test checks ramp's side).
// Loopback only (rtps_node.js).
//   node unauthenticated_publisher.js SOURCE_DIR DOMAIN SECONDS
"use strict";

const [src, domainText, secondsText] = process.argv.slice(2);
const { ros2, definition, loadRampMessages, loopbackSocket, RtpsPublisher } =
  require("./rtps_node.js");
loadRampMessages(src);

async function main() {
  const node = new ros2.RosNode({
    name: "unauthenticated",
    domainId: Number(domainText),
    addresses: ["127.0.0.1"],
    udpSocketCreate: loopbackSocket,
  });
  await node.start();
  let statuses = 0;
  node.subscribe({ topic: "/ramp/status", dataType: "ramp_msgs/msg/Status",
                   msgDefinition: definition("ramp_msgs/Status") })
      .on("message", () => ++statuses);
  const goal = new RtpsPublisher(node._participant, "/goal_pose", "geometry_msgs/msg/PoseStamped", 1002);
  const odom = new RtpsPublisher(node._participant, "/odom", "nav_msgs/msg/Odometry", 1001);
  const until = Date.now() + 1000 * Number(secondsText);
  while (Date.now() < until) {
    const ms = Date.now();
    const stamp = { sec: Math.floor(ms / 1000), nanosec: (ms % 1000) * 1e6 };
    goal.publish({ header: { stamp, frame_id: "odom" },
                   pose: { position: { x: 30, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } } });
    odom.publish({
      header: { stamp, frame_id: "odom" },
      child_frame_id: "base_link",
      pose: { pose: { position: { x: 4, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
              covariance: new Float64Array(36) },
      twist: { twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } },
               covariance: new Float64Array(36) },
    });
    await new Promise((r) => setTimeout(r, 100));
  }
  console.log(`unauthenticated: participants ${node._participant._participants.size}, goal_pose readers ${goal.matched}, odom readers ${odom.matched}, statuses ${statuses}`);
  await node.shutdown();
}

main().catch((e) => {
  console.log(`FAIL: ${e.stack}`);
  process.exit(1);
});
