// The pieces of a ROS 2 node on @foxglove/ros2 and @foxglove/rtps that the
// interop scripts share: the packages, the message definitions (the ROS 2
// common ones and ramp_msgs read from the IDL ramp is built from), UDP
// sockets confined to loopback, and a publisher (@foxglove/ros2 1.0.8 only
// subscribes). `require`d by ramp_interop.js and unauthenticated_publisher.js.
"use strict";

const fs = require("fs");
const path = require("path");

let ros2, rtps, MessageWriter, common;
try {
  ros2 = require("@foxglove/ros2");
  rtps = require("@foxglove/rtps");
  ({ UdpSocketNode: rtps.UdpSocketNode } = require("@foxglove/rtps/nodejs"));
  ({ MessageWriter } = require("@foxglove/rosmsg2-serialization"));
  common = require("@foxglove/rosmsg-msgs-common").ros2humble;
} catch (e) {
  console.log(`FAIL: ${e.message}\n  install the pinned packages: scripts/setup (npm ci in tests/interop)`);
  process.exit(1);
}

// ---- message definitions: the ROS 2 common ones, and ramp_msgs read from
// the IDL the binary was built from (app/dds/idl/ramp_msgs.idl: @final
// structs of primitives, strings, nested types and unbounded sequences). ----
const defs = { ...common };
const kIdlPrimitive = { boolean: "bool", octet: "uint8", double: "float64", float: "float32" };
function rosType(idl) {
  const nested = /^(\w+)::msg::dds_::(\w+)_$/.exec(idl);
  if (nested) return { type: `${nested[1]}/${nested[2]}`, isComplex: true };
  return { type: kIdlPrimitive[idl] ?? idl, isComplex: false };
}
function readIdl(file) {
  const text = fs.readFileSync(file, "utf8").replace(/\/\/[^\n]*/g, "");
  const pkg = /module\s+(\w+)\s*\{\s*module\s+msg/.exec(text)[1];
  for (const [, name, body] of text.matchAll(/@final\s+struct\s+(\w+)_\s*\{([^}]*)\}/g)) {
    const definitions = [];
    for (const [, seq, scalar, field] of body.matchAll(/(?:sequence<\s*([\w:]+)\s*>|([\w:]+))\s+(\w+)\s*;/g)) {
      definitions.push({ name: field, ...rosType(seq ?? scalar), isArray: seq != undefined });
    }
    defs[`${pkg}/${name}`] = { name: `${pkg}/${name}`, definitions };
  }
}
// The root type first, then every type it reaches (what MessageReader wants).
function definition(root) {
  const out = [], seen = new Set();
  const visit = (name) => {
    if (seen.has(name)) return;
    const d = defs[name];
    if (d == undefined) throw new Error(`no definition of ${name}`);
    seen.add(name);
    out.push(d);
    for (const f of d.definitions) if (f.isComplex) visit(f.type);
  };
  visit(root);
  return out;
}

// ---- loopback-only UDP ----
const refused = { sends: 0 };
const loopbackSocket = async (options) => {
  const s = await rtps.UdpSocketNode.Create(options);
  const bind = s.bind.bind(s), send = s.send.bind(s);
  s.bind = (o) => bind({ ...o, address: "127.0.0.1" });
  s.addMembership = async () => {}; // no multicast group on any interface
  s.send = async (data, offset, length, port, address) => {
    if (!address.startsWith("127.")) {
      ++refused.sends; // the SPDP multicast announcement: loopback only
      return;
    }
    await send(data, offset, length, port, address);
  };
  return s;
};

// ---- a ROS 2 publisher on @foxglove/rtps ----
const now = () => {
  const ms = Date.now();
  return { sec: Math.floor(ms / 1000), nsec: (ms % 1000) * 1e6 };
};
// A user writer, announced on the participant's PublicationsWriter exactly as
// Participant.subscribe() announces a reader, and linked to every remote
// reader of the same topic and type (the matching rtps does for readers).
class RtpsPublisher {
  constructor(participant, topic, dataType, key) {
    this.p = participant;
    this.topicName = `rt${topic}`;
    this.typeName = dataType.replace(/^(\w+)\/msg\/(\w+)$/, "$1::msg::dds_::$2_");
    this.msgWriter = new MessageWriter(definition(dataType.replace("/msg/", "/")));
    const entityId = rtps.makeEntityId(key, rtps.EntityKind.AppdefWriterNoKey);
    this.guid = rtps.makeGuid(participant.attributes.guidPrefix, entityId);
    const attrs = {
      guidPrefix: participant.attributes.guidPrefix,
      entityId,
      topicName: this.topicName,
      typeName: this.typeName,
      durability: rtps.Durability.Volatile,
      reliability: { kind: rtps.Reliability.Reliable, maxBlockingTime: { sec: 0, nsec: 100e6 } },
      history: { kind: rtps.HistoryKind.KeepLast, depth: 10 },
      protocolVersion: participant.attributes.protocolVersion,
      vendorId: participant.attributes.vendorId,
    };
    this.writer = new rtps.Writer(attrs);
    this.matched = 0;
    participant._writers.set(entityId, this.writer);
    participant.on("discoveredSubscription", (r) => this.link(r));
    this.announce(attrs);
  }
  announce(a) {
    const pubs = this.p._writers.get(rtps.EntityIdBuiltin.PublicationsWriter);
    const q = new rtps.Parameters();
    q.topicName(a.topicName);
    q.typeName(a.typeName);
    q.durability(a.durability);
    q.reliability(a.reliability);
    q.history(a.history);
    q.protocolVersion(a.protocolVersion);
    q.vendorId(a.vendorId);
    q.endpointGuid(this.guid);
    q.adlinkEntityFactory(1);
    q.finish();
    pubs.history.set({
      timestamp: now(),
      kind: rtps.ChangeKind.Alive,
      writerGuid: rtps.makeGuid(this.p.attributes.guidPrefix, rtps.EntityIdBuiltin.PublicationsWriter),
      sequenceNumber: pubs.history.nextSequenceNum(),
      data: q.data,
      instanceHandle: this.guid,
    });
    void this.p.sendMetatrafficChanges(pubs);
  }
  link(reader) {
    if (reader.topicName !== this.topicName || reader.typeName !== this.typeName) return;
    const view = this.p._participants.get(reader.guidPrefix);
    if (view == undefined) return;
    const ids = view.localWriterIdToRemoteReaderIds.get(this.writer.attributes.entityId) ?? [];
    if (!ids.includes(reader.entityId)) {
      ids.push(reader.entityId);
      ++this.matched;
    }
    view.localWriterIdToRemoteReaderIds.set(this.writer.attributes.entityId, ids);
  }
  publish(msg) {
    const h = this.writer.history;
    h.set({
      timestamp: now(),
      kind: rtps.ChangeKind.Alive,
      writerGuid: this.guid,
      sequenceNumber: h.nextSequenceNum(),
      data: this.msgWriter.writeMessage(msg),
      instanceHandle: this.guid,
    });
    void this.p.sendDefaultChanges(this.writer);
  }
}

// Loads ramp_msgs' definitions from the IDL under the source tree `src`.
function loadRampMessages(src) {
  readIdl(path.join(src, "app/dds/idl/ramp_msgs.idl"));
}

module.exports = { ros2, rtps, definition, loadRampMessages, loopbackSocket, refused, RtpsPublisher };
