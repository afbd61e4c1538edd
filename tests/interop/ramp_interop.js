#!/usr/bin/env node
// ramp against an independent ROS 2 / RTPS implementation: @foxglove/ros2 (and
// the @foxglove/rtps stack under it; pinned in package-lock.json, installed by
// scripts/setup). `ramp replay` of a real capture runs on loopback; this
// script is a second ROS 2 node that
//   - subscribes to /ramp/map, /ramp/terrain_grid (foxglove_msgs/Grid, what
//     Foxglove's 3D panel draws), /ramp/plan, /ramp/status and /diagnostics
//     with @foxglove/ros2 and checks the decoded values against each other
//     and against the binary's own final report;
//   - publishes /odom, /tf and /goal_pose (ramp must act on them: the status
//     reports the published poses, their count and the goal; /tf carries
//     map -> odom, as a localiser publishes it, and /tf_static (transient
//     local, as tf2's static broadcaster) earth -> utm, a tree of its own: a
//     goal in map is taken transformed into odom, one in utm is refused with
//     the reason).
// @foxglove/ros2 1.0.8 only subscribes; the publishers are @foxglove/rtps
// writers announced through the participant's own discovery writer (see
// RtpsPublisher in rtps_node.js), with CDR from @foxglove/rosmsg2-serialization. The common
// message definitions are @foxglove/rosmsg-msgs-common's; ramp_msgs' are read
// from app/dds/idl/ramp_msgs.idl (one description, the one ramp is built from).
//
// Loopback only: every socket of the JS participant is bound to 127.0.0.1,
// joins no multicast group and may send only to 127.0.0.0/8 (anything else is
// dropped and counted). Cyclone finds it through a unicast peer on its
// discovery port (the test's own Cyclone XML, derived from
// config/cyclonedds-loopback.xml).
//
//   node ramp_interop.js RAMP_BINARY SOURCE_DIR SHARED_DIR
// Exit 0 pass, 1 fail, 77 skip (no shared capture).
"use strict";

const fs = require("fs");
const os = require("os");
const path = require("path");
const { spawn } = require("child_process");

const [ramp, src, shared] = process.argv.slice(2);
const pcap = path.join(shared ?? "", "data/lidar/mrpt_sample_velodyne_vlp16_gps.pcap");
if (!fs.existsSync(pcap)) {
  console.log(`SKIP: ${pcap} absent (the shared captures are not checked out)`);
  process.exit(77);
}
const { ros2, rtps, definition, loadRampMessages, loopbackSocket, refused: loopback, RtpsPublisher } =
  require("./rtps_node.js");
const { readRecording, recordingFiles } = require("./mcap_check");
const defs = loadRampMessages(src);

// ---- the run ----
const domain = 200 + (process.pid % 30); // of its own, from the pid (ramp replay uses it too)
const discoveryPort = 7400 + 250 * domain; // RTPS: PB + DG * domain + d0
const work = fs.mkdtempSync(path.join(os.tmpdir(), "ramp-interop-"));
let xml = fs.readFileSync(path.join(src, "config/cyclonedds-loopback.xml"), "utf8");
xml = xml.replace("</Peers>", `  <Peer address="127.0.0.1:${discoveryPort}"/>\n      </Peers>`);
fs.writeFileSync(path.join(work, "cyclonedds.xml"), xml);
let cfg = fs.readFileSync(path.join(src, "config/sim.yaml"), "utf8");
for (const [from, to] of [["  domain_id: 0", `  domain_id: ${domain}`],
                          ["  samples: 8192", "  samples: 1024"],      // light: a shared machine
                          ["  slice_deg: 90.0", "  slice_deg: 30.0"]]) { // slices inside lidar_timeout_s
  if (!cfg.includes(from)) fail(`config/sim.yaml has no '${from}'`);
  cfg = cfg.replace(from, to);
}
fs.writeFileSync(path.join(work, "sim.yaml"), cfg);
const resolution_m = Number(/resolution_m:\s*([0-9.]+)/.exec(cfg)[1]);
const size_m = Number(/size_m:\s*([0-9.]+)/.exec(cfg)[1]);

const failures = [];
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
}
function fail(what) {
  console.log(`FAIL: ${what}`);
  process.exit(1);
}

const got = { maps: [], grids: [], plans: [], statuses: [], diagnostics: [] };
const counter = (s, name) => s.counters.find((c) => c.name === name)?.value;
// First and last packet time of a pcap (classic format, us or ns records), in ns.
function captureSpan(file) {
  const buf = fs.readFileSync(file);
  const magic = buf.readUInt32LE(0);
  const nano = magic === 0xa1b23c4d;
  if (!nano && magic !== 0xa1b2c3d4) throw new Error(`${file}: not a little-endian pcap`);
  let first = null, lastT = null;
  for (let at = 24; at + 16 <= buf.length;) {
    const t = BigInt(buf.readUInt32LE(at)) * 1000000000n + BigInt(buf.readUInt32LE(at + 4)) * (nano ? 1n : 1000n);
    if (first === null || t < first) first = t;
    if (lastT === null || t > lastT) lastT = t;
    at += 16 + buf.readUInt32LE(at + 8);
  }
  return { first, last: lastT };
}
// map -> odom: odom's origin at (3, -2) in map, turned +90 deg; the goal (3, 6)
// in map is (8, 0) in odom.
const mapToOdom = { x: 3, y: -2, qz: Math.SQRT1_2, qw: Math.SQRT1_2 };
const goalInMap = { x: 3, y: 6 }, goalInOdom = { x: 8, y: 0 };
const ns = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nsec ?? t.nanosec); // "time" decodes as nsec
const last = (a) => a[a.length - 1];

async function main() {
  const node = new ros2.RosNode({
    name: "ramp_interop",
    domainId: domain,
    addresses: ["127.0.0.1"],
    udpSocketCreate: loopbackSocket,
    log: process.env.RAMP_INTEROP_DEBUG ? console : undefined, // rtps's own trace
  });
  await node.start();
  const participant = node._participant;
  for (const [topic, type, into] of [["/ramp/map", "nav_msgs/msg/OccupancyGrid", got.maps],
                                     ["/ramp/terrain_grid", "foxglove_msgs/msg/Grid", got.grids],
                                     ["/ramp/plan", "nav_msgs/msg/Path", got.plans],
                                     ["/ramp/status", "ramp_msgs/msg/Status", got.statuses],
                                     ["/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", got.diagnostics]]) {
    node.subscribe({ topic, dataType: type, msgDefinition: definition(type.replace("/msg/", "/")) })
        .on("message", (_t, msg) => into.push(msg));
  }
  const odomPub = new RtpsPublisher(participant, "/odom", "nav_msgs/msg/Odometry", 1001);
  const goalPub = new RtpsPublisher(participant, "/goal_pose", "geometry_msgs/msg/PoseStamped", 1002);
  const tfPub = new RtpsPublisher(participant, "/tf", "tf2_msgs/msg/TFMessage", 1003);
  const tfStaticPub = new RtpsPublisher(participant, "/tf_static", "tf2_msgs/msg/TFMessage", 1004,
                                        rtps.Durability.TransientLocal);

  // 0.03 x real time: the 0.4 s capture lasts about 13 s (margin for a loaded
  // machine); stopped as soon as every check has its data (about 6 s).
  const child = spawn(ramp, ["replay", "--config", path.join(work, "sim.yaml"), "--pcap", pcap,
                             "--sensor", "vlp16", "--rate", "0.03", "--status-period-s", "0",
                             "--record", path.join(work, "interop.mcap")],
                      { env: { ...process.env, CYCLONEDDS_URI: `file://${path.join(work, "cyclonedds.xml")}` } });
  let stdout = "", stderr = "", exitCode = null;
  child.stdout.on("data", (d) => (stdout += d));
  child.stderr.on("data", (d) => (stderr += d));
  const exited = new Promise((resolve) => child.on("exit", (code) => resolve((exitCode = code))));

  // The script's phases, one step per 50 ms tick (20 Hz odometry).
  const published = []; // {stamp_s, x_m, y_m}
  const kPoses = 40;
  let phase = "handshake", settleUntil = 0, baseAccepted = 0, t = 0, stamp_s = 0;
  const odometry = (x_m, y_m) => {
    const s = last(got.statuses);
    stamp_s = Math.max(stamp_s + 1e-3, s.lidar_stamp_s); // the LiDAR's clock, as a simulator would
    const sec = Math.floor(stamp_s), nanosec = Math.round((stamp_s - sec) * 1e9);
    odomPub.publish({
      header: { stamp: { sec, nanosec }, frame_id: "odom" },
      child_frame_id: "base_link",
      pose: { pose: { position: { x: x_m, y: y_m, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
              covariance: new Float64Array(36) },
      twist: { twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } },
               covariance: new Float64Array(36) },
    });
    published.push({ stamp_s: sec + nanosec * 1e-9, x_m, y_m });
  };
  // Stamp 0: the latest transform.
  const goal = (frame_id, x_m, y_m) => goalPub.publish({
    header: { stamp: { sec: 0, nanosec: 0 }, frame_id },
    pose: { position: { x: x_m, y: y_m, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
  });
  // Stamped like the odometry (the LiDAR's clock).
  const transforms = () => {
    const sec = Math.floor(stamp_s), nanosec = Math.round((stamp_s - sec) * 1e9);
    const edge = (frame_id, child_frame_id, t) => ({
      header: { stamp: { sec, nanosec }, frame_id }, child_frame_id,
      transform: { translation: { x: t.x, y: t.y, z: 0 }, rotation: { x: 0, y: 0, z: t.qz, w: t.qw } },
    });
    tfPub.publish({ transforms: [edge("map", "odom", mapToOdom)] });
    tfStaticPub.publish({ transforms: [edge("earth", "utm", { x: 0, y: 0, qz: 0, qw: 1 })] });
  };
  const deadline = Date.now() + 45000;
  while (Date.now() < deadline && exitCode === null && phase !== "done") {
    await new Promise((r) => setTimeout(r, 50));
    ++t;
    const s = last(got.statuses);
    if (s == undefined || s.lidar_stamp_s <= 0 || odomPub.matched === 0) continue;
    // A localiser at 20 Hz; the static broadcaster's set again each time too (one
    // static edge, replaced by the same).
    if (phase !== "handshake" && tfPub.matched > 0 && tfStaticPub.matched > 0) transforms();
    if (phase === "handshake") {
      // Until ramp has taken one sample: both sides have matched.
      if ((counter(s, "odom.accepted") ?? 0n) > 0n) {
        phase = "settle";
        settleUntil = got.statuses.length + 2;
      } else if (t % 4 === 0) {
        odometry(0.5, 0.0);
      }
    } else if (phase === "settle") {
      // Nothing sent: two statuses later the count is final.
      if (got.statuses.length >= settleUntil) {
        baseAccepted = counter(s, "odom.accepted");
        phase = "poses";
        goal("utm", 8.0, 0.0); // not connected to odom: refused, with the reason
      }
    } else if (phase === "poses") {
      const k = published.length;
      odometry(0.5 + 0.01 * k, 0.002 * k); // each pose distinct
      if (published.length % 10 === 0 && goalPub.matched > 0 && s.goal_rejection !== "") goal("map", goalInMap.x, goalInMap.y);
      if (published.filter((p) => p.x_m !== 0.5).length >= kPoses) phase = "drain";
    } else if (phase === "drain") {
      const want = baseAccepted + BigInt(kPoses);
      // The control cycle's pose trails the input by up to a cycle: wait for both.
      if (counter(s, "odom.accepted") === want && s.x_m === last(published).x_m &&
          s.goal_active && got.plans.length > 0 &&
          got.maps.length > 0 && got.grids.length > 0 && got.diagnostics.length > 0) {
        phase = "done";
      }
    }
  }
  if (exitCode === null) child.kill("SIGINT");
  await exited;
  await node.shutdown();
  // The recording of the run (mcap_check.js): the inputs ramp accepted.
  const recording = await readRecording(recordingFiles(path.join(work, "interop.mcap")), defs);
  report(published, baseAccepted, kPoses, stdout, stderr, exitCode, phase, recording);
}

function report(published, baseAccepted, kPoses, stdout, stderr, exitCode, phase, recording) {
  const poses = published.filter((p) => p.x_m !== 0.5);
  const lastPose = last(poses);
  console.log(`phase reached: ${phase}; received ${got.maps.length} maps, ${got.grids.length} grids, ${got.plans.length} plans, ` +
              `${got.statuses.length} statuses, ${got.diagnostics.length} diagnostics; ` +
              `published ${published.length} odometry samples; ${loopback.sends} non-loopback sends refused`);
  check(exitCode === 0, `ramp replay exited 0 after SIGINT (got ${exitCode})`);

  // Map: geometry from the config, ROS occupancy values, cross-checked with
  // the binary's own counters.
  const m = last(got.maps);
  check(m != undefined, "an OccupancyGrid arrived on /ramp/map");
  if (m != undefined) {
    const cells = Math.round(size_m / resolution_m);
    check(m.header.frame_id === "odom", `map frame_id odom (${m.header.frame_id})`);
    check(Math.abs(m.info.resolution - resolution_m) < 1e-6 && m.info.width === cells &&
          m.info.height === cells && m.data.length === cells * cells,
          `map ${m.info.width} x ${m.info.height} at ${m.info.resolution} m = map.size_m / resolution_m`);
    const hist = { "-1": 0, 0: 0, 100: 0, other: 0 };
    for (const v of m.data) hist[v in hist ? v : "other"]++;
    check(hist.other === 0 && hist[0] > 0 && hist[-1] > 0,
          `map cells are -1/0/100 only: ${hist[-1]} unknown, ${hist[0]} free, ${hist[100]} occupied`);
    // Stamped in the data's clock: the newest point the map holds lies in
    // the capture (its packets' pcap record times), not in this machine's.
    const span = captureSpan(pcap);
    const outside = got.maps.filter((x) => ns(x.header.stamp) < span.first || ns(x.header.stamp) > span.last + 1000000n);
    check(outside.length === 0,
          `every map stamp lies in the capture [${span.first}, ${span.last}] ns (${outside.length} outside)`);
  }
  // The terrain as a Grid: the map's cells and origin, 8 bytes a cell, two
  // float32 fields, stamped as a map was.
  const g = last(got.grids);
  check(g != undefined, "a foxglove_msgs/Grid arrived on /ramp/terrain_grid");
  if (g != undefined && m != undefined) {
    const fields = g.fields.map((f) => `${f.name}@${f.offset}:${f.type}`).join(",");
    check(g.frame_id === "odom" && g.column_count === m.info.width &&
          Math.abs(g.cell_size.x - m.info.resolution) < 1e-6 && g.cell_stride === 8 &&
          g.row_stride === 8 * m.info.width && g.data.length === 8 * m.data.length &&
          g.pose.position.x === m.info.origin.position.x && fields === "elevation_m@0:7,slope_rad@4:7",
          `Grid ${g.column_count} columns of ${g.cell_size.x} m in ${g.frame_id}, fields ${fields}: the map's geometry`);
    const mapStamps = new Set(got.maps.map((x) => ns(x.header.stamp)));
    check(mapStamps.has(ns(g.timestamp)) || ns(g.timestamp) > ns(m.header.stamp),
          "the Grid is stamped as a map is (the newest point it holds)");
  }
  // Status: the published inputs acted on, and consistent with the rest.
  const s = last(got.statuses);
  check(s != undefined, "a ramp_msgs/Status arrived on /ramp/status");
  if (s == undefined) return finish(stdout, stderr);
  const accepted = counter(s, "odom.accepted");
  check(accepted === baseAccepted + BigInt(kPoses),
        `status odom.accepted ${accepted} = ${baseAccepted} (handshake) + ${kPoses} published poses`);
  const rejected = s.counters.filter((c) => c.name.startsWith("odom.") && c.name !== "odom.accepted" && c.value > 0n);
  check(rejected.length === 0, `no odometry sample rejected (${rejected.map((c) => c.name).join(", ")})`);
  check(lastPose != undefined && s.x_m === lastPose.x_m && s.y_m === lastPose.y_m &&
        Math.abs(s.odom_stamp_s - lastPose.stamp_s) < 1e-6,
        `status pose (${s.x_m}, ${s.y_m}) at ${s.odom_stamp_s} s is the last published pose`);
  // Every status after the first accepted sample shows a published pose (the
  // control cycle's, x/y) and a published stamp (the input's newest; the two
  // may be a sample apart).
  const poseKeys = new Set(published.map((p) => `${p.x_m},${p.y_m}`));
  const stampKeys = new Set(published.map((p) => p.stamp_s.toFixed(6)));
  const foreign = got.statuses.filter((x) => (counter(x, "odom.accepted") ?? 0n) > 0n &&
      (!poseKeys.has(`${x.x_m},${x.y_m}`) || !stampKeys.has(x.odom_stamp_s.toFixed(6))));
  check(foreign.length === 0, `every status pose and odometry stamp is a published one (${foreign.length} not` +
        `${foreign.map((x) => `: (${x.x_m}, ${x.y_m}) at ${x.odom_stamp_s}`).join("")})`);
  const refused = got.statuses.find((x) => x.goal_rejection !== "");
  check(refused != undefined && refused.goal_rejection === "frame not connected to the odom frame by tf" &&
        counter(s, "goal.frame_not_connected") === 1n,
        `the goal in frame 'utm' was refused: "${refused?.goal_rejection}"`);
  const tfRefused = s.counters.filter((c) => c.name.startsWith("tf.") && !c.name.startsWith("tf.lookup") &&
                                            c.name !== "tf.accepted" && c.value > 0n);
  check(counter(s, "tf.accepted") > 0n && tfRefused.length === 0 && counter(s, "tf.lookup_ok") >= 1n,
        `ramp took /tf and /tf_static (${counter(s, "tf.accepted")} transforms, none refused: ` +
        `${tfRefused.map((c) => c.name).join(", ")}) and transformed the goal`);
  check(s.goal_active && Math.abs(s.goal_x_m - goalInOdom.x) < 1e-9 && Math.abs(s.goal_y_m - goalInOdom.y) < 1e-9,
        `status shows the goal published in map (${goalInMap.x}, ${goalInMap.y}) in odom: ` +
        `(${s.goal_active}, ${s.goal_x_m}, ${s.goal_y_m}) = (${goalInOdom.x}, ${goalInOdom.y})`);
  // Maps stamped no later than the status were written before it was built
  // (one telemetry thread, one clock): the status counted each of them.
  // Distinct stamps: @foxglove/rtps hands a retransmitted sample on again.
  const before = new Set(got.maps.map((x) => ns(x.header.stamp))
                                 .filter((t) => t <= ns(s.header.stamp))).size;
  check(before > 0 && counter(s, "dds.maps_written") >= BigInt(before),
        `dds.maps_written ${counter(s, "dds.maps_written")} >= ${before} maps received stamped before the last status`);
  // Plan: odom frame, starts at a pose ramp was given.
  check(got.plans.length > 0 && got.plans.every((p) => p.header.frame_id === "odom" && p.poses.length > 1),
        `${got.plans.length} Paths in odom with more than one pose`);
  const starts = got.plans.map((p) => p.poses[0].pose.position);
  const xs = new Set(published.map((p) => p.x_m));
  check(starts.some((p) => xs.has(p.x)),
        "a plan starts at a published odometry pose");
  // Diagnostics: one status per component, ROS levels, the goal's refusal.
  const d = last(got.diagnostics);
  check(d != undefined && d.status.length >= 5 && d.status.every((c) => c.level <= 3 && c.hardware_id === "ramp"),
        `DiagnosticArray of ${d?.status.length} components, levels OK..STALE, hardware_id ramp`);
  check(d != undefined && d.status.map((c) => c.name).join(",") === got.diagnostics[0].status.map((c) => c.name).join(","),
        `the same components every time: ${d?.status.map((c) => c.name).join(", ")}`);
  // The final report (stdout) counts at least what the last status did.
  // The report walks the counter descriptions: "  control.cycles   83 cycles   ...".
  const reported = (name) => Number(new RegExp(`^\\s*${name.replace(".", "\\.")}\\s+(\\d+) `, "m").exec(stdout)?.[1]);
  const cycles = reported("control.cycles");
  const plans = reported("control.plans");
  check(cycles >= Number(counter(s, "control.cycles")) && Number(counter(s, "control.cycles")) > 0,
        `final report ${cycles} control cycles >= last status ${counter(s, "control.cycles")}`);
  const distinctPlans = new Set(got.plans.map((p) => ns(p.header.stamp))).size;
  check(plans >= Number(counter(s, "control.plans")) && distinctPlans <= plans,
        `final report ${plans} plans >= last status ${counter(s, "control.plans")} and >= distinct Paths received ${distinctPlans}`);
  // The recording holds exactly the accepted inputs: every odometry sample
  // ramp counted as accepted, and the goal as sent (in map), not the refused one.
  for (const p of recording.problems) check(false, `recording: ${p}`);
  const odom = recording.topics.get("/odom")?.messages ?? [];
  const goals = recording.topics.get("/goal_pose")?.messages ?? [];
  check(odom.length === reported("odom.accepted") && odom.length > 0,
        `recorded ${odom.length} odometry samples = ${reported("odom.accepted")} accepted`);
  check(poses.every((p) => odom.some((o) => o.pose.pose.position.x === p.x_m && o.pose.pose.position.y === p.y_m)),
        "every published pose is in the recording");
  check(goals.length === reported("goal.accepted") && goals.length > 0 && goals.every((g) => g.header.frame_id === "map"),
        `recorded ${goals.length} goals = ${reported("goal.accepted")} accepted, all as sent in map`);
  finish(stdout, stderr);
}

function finish(stdout, stderr) {
  fs.rmSync(work, { recursive: true, force: true });
  if (failures.length > 0) {
    console.log(`--- ramp stdout\n${stdout}--- ramp stderr\n${stderr}`);
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
  console.log("PASS: ramp and @foxglove/ros2 interoperate on loopback");
  process.exit(0);
}

main().catch((e) => {
  console.log(`FAIL: ${e.stack}`);
  process.exit(1);
});
