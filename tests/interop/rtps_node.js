// The pieces of a ROS 2 node on @foxglove/ros2 and @foxglove/rtps that the
// interop scripts share: the packages, the message definitions (the ROS 2
// common ones and ramp_msgs read from the IDL ramp is built from), UDP
// sockets confined to loopback, and a publisher (@foxglove/ros2 1.0.8 only
// subscribes). `require`d by ramp_interop.js and unauthenticated_publisher.js.
"use strict";


let ros2, rtps, MessageWriter;
try {
  ros2 = require("@foxglove/ros2");
  rtps = require("@foxglove/rtps");
  ({ UdpSocketNode: rtps.UdpSocketNode } = require("@foxglove/rtps/nodejs"));
  ({ MessageWriter } = require("@foxglove/rosmsg2-serialization"));
} catch (e) {
  console.log(`FAIL: ${e.message}\n  install the pinned packages: scripts/setup (npm ci in tests/interop)`);
  process.exit(1);
}

// ---- message definitions (ros_defs.js): the ROS 2 common ones, and
// ramp_msgs read from the IDL the binary was built from. ----
const { rosDefinitions, definitionOf } = require("./ros_defs");
let defs = null;
// The root type first, then every type it reaches (what MessageReader wants).
function definition(root) {
  if (defs == null) throw new Error("loadRampMessages(src) first");
  return definitionOf(defs, root);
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
// durability: rtps.Durability.Volatile, or TransientLocal as tf2's static
// broadcaster offers it.
class RtpsPublisher {
  constructor(participant, topic, dataType, key, durability = rtps.Durability.Volatile) {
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
      durability,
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

// Loads the definitions, ramp_msgs from the IDL under the source tree `src`;
// returns them ({ "pkg/Name": {name, definitions} }).
function loadRampMessages(src) {
  defs = rosDefinitions(src);
  return defs;
}

module.exports = { ros2, rtps, definition, loadRampMessages, loopbackSocket, refused, RtpsPublisher };
