#!/usr/bin/env node
// ramp's MCAP recording read by independent code: @mcap/core (with
// @mcap/support's zstd and @mcap/nodejs's file handles) reads every record of
// every file, streaming (CRCs checked) and through the summary's indexes;
// @foxglove/rosmsg parses each channel's ros2msg schema and
// @foxglove/rosmsg2-serialization decodes every message with it. Each
// schema's types must equal the independent definitions (ros_defs.js), and
// each decoded message re-encodes to the recorded bytes.
//
// As a test: `ramp replay` of a real capture with --record, rotated into
// several files (record.max_file_mb), then the checks above and the channels
// against the topics ramp publishes; and a replay recording to an unwritable
// path, which must count it and stop cleanly.
//   node mcap_check.js RAMP_BINARY SOURCE_DIR SHARED_DIR
// Exit 0 pass, 1 fail, 77 skip (no shared capture).
"use strict";

const fs = require("fs");
const os = require("os");
const path = require("path");
const { spawnSync } = require("child_process");

// What a reader of every file found: per topic its type and messages.
// files: paths; defs: the independent definitions. Returns
// { problems: [string], topics: Map(topic -> {type, messages: [decoded]}) }.
async function readRecording(files, defs) {
  const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
  const { loadDecompressHandlers } = require("@mcap/support");
  const { FileHandleReadable } = require("@mcap/nodejs");
  const { parse } = require("@foxglove/rosmsg");
  const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
  const decompressHandlers = await loadDecompressHandlers();
  const problems = [];
  const topics = new Map();
  for (const file of files) {
    const where = path.basename(file);
    // Streaming: every record in file order, CRCs validated.
    const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
    stream.append(fs.readFileSync(file));
    const kinds = {};
    let streamed = 0;
    for (let r; (r = stream.nextRecord()) != undefined;) {
      kinds[r.type] = (kinds[r.type] ?? 0) + 1;
      if (r.type === "Message") ++streamed;
    }
    if (!stream.done()) problems.push(`${where}: the stream reader stopped before the end`);
    for (const k of ["Header", "Schema", "Channel", "Message", "DataEnd", "Footer"]) {
      if (!kinds[k]) problems.push(`${where}: no ${k} record`);
    }
    // Indexed: the summary, its chunk indexes, every message through them.
    const handle = await fs.promises.open(file);
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
    const stats = reader.statistics;
    if (reader.header.profile !== "ros2") problems.push(`${where}: profile '${reader.header.profile}'`);
    if (stats == undefined) problems.push(`${where}: no statistics`);
    if (stats && BigInt(streamed) !== stats.messageCount) {
      problems.push(`${where}: ${streamed} messages streamed, statistics say ${stats.messageCount}`);
    }
    if (stats && stats.chunkCount !== reader.chunkIndexes.length) {
      problems.push(`${where}: ${reader.chunkIndexes.length} chunk indexes, statistics say ${stats.chunkCount}`);
    }
    const decoders = new Map();
    for (const [id, ch] of reader.channelsById) {
      const schema = reader.schemasById.get(ch.schemaId);
      if (schema?.encoding !== "ros2msg" || ch.messageEncoding !== "cdr") {
        problems.push(`${where}: ${ch.topic}: encodings '${schema?.encoding}' / '${ch.messageEncoding}'`);
        continue;
      }
      const parsed = parse(new TextDecoder().decode(schema.data), { ros2: true });
      compareDefinitions(parsed, schema.name, defs, `${where}: ${ch.topic}`, problems);
      decoders.set(id, { reader: new MessageReader(parsed), writer: new MessageWriter(parsed), topic: ch.topic });
      if (!topics.has(ch.topic)) topics.set(ch.topic, { type: schema.name, messages: [] });
    }
    let indexed = 0;
    for await (const m of reader.readMessages()) {
      ++indexed;
      const d = decoders.get(m.channelId);
      if (d == undefined) continue;
      try {
        const msg = d.reader.readMessage(m.data);
        const again = d.writer.writeMessage(msg);
        if (Buffer.compare(Buffer.from(again), Buffer.from(m.data)) !== 0) {
          problems.push(`${where}: ${d.topic}: a message re-encodes to other bytes (${again.length} vs ${m.data.length})`);
        }
        topics.get(d.topic).messages.push(msg);
      } catch (e) {
        problems.push(`${where}: ${d.topic}: a message does not decode: ${e.message}`);
      }
    }
    if (indexed !== streamed) problems.push(`${where}: ${indexed} messages indexed, ${streamed} streamed`);
    await handle.close();
  }
  return { problems, topics };
}

// The schema's types against the independent ones: same fields, in order,
// same types (constants aside).
function compareDefinitions(parsed, rootName, defs, where, problems) {
  const fields = (d) => d.definitions.filter((f) => !f.isConstant)
    .map((f) => `${f.type}${f.isArray ? `[${f.arrayLength ?? ""}]` : ""} ${f.name}`).join("; ");
  const rootType = rootName.replace("/msg/", "/");
  for (const d of parsed) {
    const name = d.name ?? rootType;
    const ref = defs[name];
    if (ref == undefined) {
      problems.push(`${where}: no independent definition of ${name}`);
    } else if (fields(d) !== fields(ref)) {
      problems.push(`${where}: ${name} differs:\n    recorded:    ${fields(d)}\n    independent: ${fields(ref)}`);
    }
  }
}

// The topics ramp publishes with their types (app/dds/output_topics.hpp), and the
// inputs it records (app/dds/input_tap.hpp).
const kPublished = {
  "/ramp/map": "nav_msgs/msg/OccupancyGrid",
  "/ramp/terrain": "ramp_msgs/msg/TerrainGrid",
  "/ramp/terrain_grid": "foxglove_msgs/msg/Grid",
  "/ramp/plan": "nav_msgs/msg/Path",
  "/ramp/plan_steps": "ramp_msgs/msg/Plan",
  "/ramp/cmd": "ramp_msgs/msg/WheelCommand",
  "/ramp/cmd_twist": "geometry_msgs/msg/TwistStamped",
  "/ramp/status": "ramp_msgs/msg/Status",
  "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
  "/ramp/scan": "sensor_msgs/msg/PointCloud2",
  "/ramp/rollouts": "sensor_msgs/msg/PointCloud2",
  "/odom": "nav_msgs/msg/Odometry",
  "/goal_pose": "geometry_msgs/msg/PoseStamped",
};

// The recording's files in order: FILE.mcap, FILE_1.mcap, ...
function recordingFiles(file) {
  const out = [];
  for (let i = 0; ; ++i) {
    const f = i === 0 ? file : file.replace(/\.mcap$/, `_${i}.mcap`);
    if (!fs.existsSync(f)) return out;
    out.push(f);
  }
}

function checkTopics(topics, problems) {
  for (const [topic, t] of topics) {
    if (kPublished[topic] !== t.type) problems.push(`${topic}: type ${t.type}, ramp publishes ${kPublished[topic]}`);
  }
  for (const topic of Object.keys(kPublished)) {
    if (!topics.has(topic)) problems.push(`no channel ${topic}`);
  }
}

// The Grid against the TerrainGrid of the same map: geometry, fields, and
// every cell's elevation and slope (NaN where there is no ground).
function checkTerrainGrid(grid, terrain) {
  if (grid == undefined || terrain == undefined) return "no Grid or no TerrainGrid message";
  const stamp = (t) => `${t.sec}.${t.nanosec}`;
  if (stamp(grid.timestamp) !== stamp(terrain.header.stamp)) return "the last Grid and TerrainGrid differ in stamp";
  const { width, height, resolution, origin } = terrain.info;
  const names = grid.fields.map((f) => `${f.name}@${f.offset}:${f.type}`).join(",");
  if (grid.frame_id !== terrain.header.frame_id || grid.column_count !== width ||
      grid.cell_stride !== 8 || grid.row_stride !== 8 * width || grid.data.length !== 8 * width * height ||
      Math.abs(grid.cell_size.x - resolution) > 1e-6 || grid.pose.position.x !== origin.position.x ||
      names !== "elevation_m@0:7,slope_rad@4:7") {
    return `geometry or fields differ from the terrain's (${names}, ${grid.column_count} columns)`;
  }
  const view = new DataView(grid.data.buffer, grid.data.byteOffset, grid.data.byteLength);
  const same = (a, b) => (Number.isNaN(a) && Number.isNaN(b)) || a === b;
  for (let i = 0; i < width * height; ++i) {
    const e = view.getFloat32(8 * i, true), s = view.getFloat32(8 * i + 4, true);
    if (!same(e, terrain.elevation_m[i]) || !same(s, terrain.slope_rad[i])) return `cell ${i} differs from the terrain`;
  }
  return "";
}

async function main() {
  const [ramp, src, shared] = process.argv.slice(2);
  const lidar = path.join(shared ?? "", "data/lidar");
  const pcap = path.join(lidar, "nebula_vlp32_from_db3.pcap");
  if (!fs.existsSync(pcap)) {
    console.log(`SKIP: ${pcap} absent (the shared captures are not checked out)`);
    process.exit(77);
  }
  const { rosDefinitions } = require("./ros_defs");
  const work = fs.mkdtempSync(path.join(os.tmpdir(), "ramp-mcap-"));
  // A domain of its own; scan and rollouts on; small chunks and files so the
  // short capture fills several of each.
  const config = fs.readFileSync(path.join(src, "config/sim.yaml"), "utf8")
    .replace("  domain_id: 0", `  domain_id: ${100 + (process.pid % 100)}`)
    .replace(/  scan_rate_hz: [\d.]+/, "  scan_rate_hz: 2.0")
    .replace(/  rollouts_rate_hz: [\d.]+/, "  rollouts_rate_hz: 2.0")
    .replace(/  max_file_mb: [\d.]+/, "  max_file_mb: 0.05")
    .replace(/  chunk_kb: \d+/, "  chunk_kb: 16");
  fs.writeFileSync(path.join(work, "sim.yaml"), config);
  const file = path.join(work, "replay.mcap");
  const run = spawnSync(ramp, ["replay", "--config", path.join(work, "sim.yaml"), "--pcap", pcap,
                               "--sensor", "vlp32c", "--calib", path.join(lidar, "ref/calib/cal_nebula_VLP32.yaml"),
                               "--goal", "20,0", "--status-period-s", "0", "--record", file],
                        { encoding: "utf8", timeout: 120000 });
  const files = recordingFiles(file);
  const { problems, topics } = await readRecording(files, rosDefinitions(src));
  if (run.status !== 0) problems.push(`ramp replay exited ${run.status}`);
  if (files.length < 2) problems.push(`${files.length} file(s): record.max_file_mb did not rotate`);
  checkTopics(topics, problems);
  const recorded = Number(/recorded (\d+) messages/.exec(run.stderr)?.[1]);
  const read = [...topics.values()].reduce((n, t) => n + t.messages.length, 0);
  if (!(read > 0 && read === recorded)) problems.push(`${read} messages read, ramp recorded ${recorded}`);
  for (const topic of ["/ramp/map", "/ramp/plan", "/ramp/status", "/ramp/scan"]) {
    if (!(topics.get(topic)?.messages.length > 0)) problems.push(`no message on ${topic}`);
  }
  const map = topics.get("/ramp/map")?.messages.at(-1);
  if (map && !(map.header.frame_id === "odom" && map.data.length === map.info.width * map.info.height)) {
    problems.push(`the last map decodes wrong (frame '${map.header.frame_id}', ${map.data.length} cells)`);
  }
  const gridProblem = checkTerrainGrid(topics.get("/ramp/terrain_grid")?.messages.at(-1),
                                       topics.get("/ramp/terrain")?.messages.at(-1));
  if (gridProblem) problems.push(`/ramp/terrain_grid: ${gridProblem}`);
  // An unwritable path: counted and reported, the run goes on to a clean stop.
  const bad = spawnSync(ramp, ["replay", "--config", path.join(work, "sim.yaml"), "--pcap", pcap,
                               "--sensor", "vlp32c", "--calib", path.join(lidar, "ref/calib/cal_nebula_VLP32.yaml"),
                               "--status-period-s", "0", "--record", "/nonexistent-dir/replay.mcap"],
                        { encoding: "utf8", timeout: 120000 });
  const notOpened = Number(/(\d+) file\(s\) not opened/.exec(bad.stderr)?.[1]);
  if (!(bad.status === 0 && /stopped cleanly/.test(bad.stderr) && notOpened >= 1)) {
    problems.push(`an unwritable --record path: exit ${bad.status}, ${notOpened} file(s) not opened:\n${bad.stderr}`);
  }
  console.log(`${files.length} files, ${read} messages on ${topics.size} channels: ` +
              [...topics].map(([t, v]) => `${t} ${v.messages.length}`).join(", "));
  fs.rmSync(work, { recursive: true, force: true });
  if (problems.length > 0) {
    console.log(`--- ramp stderr\n${run.stderr}`);
    for (const p of problems) console.log(`FAIL: ${p}`);
    process.exit(1);
  }
  console.log("PASS: every record read, every message decoded by @mcap/core and @foxglove/rosmsg2-serialization");
  process.exit(0);
}

module.exports = { readRecording, recordingFiles, checkTopics };

if (require.main === module) {
  main().catch((e) => {
    console.log(`FAIL: ${e.stack}`);
    process.exit(1);
  });
}
