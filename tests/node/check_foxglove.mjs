// A client of `dafctl foxglove` built on Foxglove's own protocol library
// (@foxglove/ws-protocol) on a running stack beside the probe source. It
// decodes the CDR channels with the OMG IDL schemas the bridge advertises
// (@foxglove/omgidl-parser, -serialization), the image and grid views (CDR
// too) also with Foxglove's own IDL of their schemas (@foxglove/schemas:
// both decodings must agree), the transforms from their JSON, and checks them:
//   - the probe's frames, CDR and image, against the probe's formulas;
//   - the stack's camera, occupancy, semantic map, loss map and pose: each
//     view equal to the CDR message of the same stamp, cell by cell;
//   - garbage, unknown channels and unknown ops get status errors, and
//     messages keep coming after them; a client that stops reading and two
//     that hang up mid-handshake and mid-frame do not stop the others.
//   node check_foxglove.mjs ws://127.0.0.1:PORT [--seconds 90]
import net from "node:net";
import WebSocket from "ws";
import pkg from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { checkFrame } from "./probe_pattern.mjs";
import { foxgloveIdl } from "./foxglove_idl.mjs";
import { isDeepStrictEqual } from "node:util";

const { FoxgloveClient } = pkg;
const url = process.argv[2];
const seconds = Number(process.argv[process.argv.indexOf("--seconds") + 1] || 90);
const failures = [];
const fail = (what) => { if (failures.length < 30) failures.push(what); };

// What we want, by the end of the topic: [suffix, kind].
const wanted = [
  ["frames", "probe_cdr"], ["frames/image", "probe_image"],
  ["rgbd", "rgbd_cdr"], ["rgbd/image", "rgbd_image"],
  ["occupancy", "occupancy_cdr"], ["occupancy/grid", "occupancy_grid"],
  ["semantic", "semantic_cdr"], ["semantic/grid", "semantic_grid"],
  ["loss_map", "loss_cdr"], ["loss_map/grid", "loss_grid"],
  ["pose", "pose_cdr"], ["pose/tf", "pose_tf"],
];
const kindOf = (topic) => {
  for (const [suffix, kind] of wanted)
    if ((topic.endsWith("/" + suffix) || topic === suffix) && !topic.includes("modular/")) return kind;
  return undefined;
};

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const readers = new Map(), foxgloveReaders = new Map(), kinds = new Map(), subscribedKinds = new Set();
const received = Object.fromEntries(wanted.map(([, k]) => [k, new Map()]));  // kind -> stamp -> decoded
let statusErrors = 0, messagesAfterGarbage = 0, garbageSentAt = null, serverName = null, slowSince = null;

client.on("serverInfo", (info) => { serverName = info.name; });
client.on("status", (s) => { if (s.level === 2) ++statusErrors; });
client.on("advertise", (channels) => {
  for (const ch of channels) {
    const kind = kindOf(ch.topic);
    if (!kind || subscribedKinds.has(kind)) continue;
    if (ch.encoding === "cdr") {
      if (ch.schemaEncoding !== "omgidl") fail(`${ch.topic}: CDR with a ${ch.schemaEncoding} schema`);
      readers.set(ch.id, new MessageReader(ch.schemaName, parseIDL(ch.schema)));
      if (kind.endsWith("_image") || kind.endsWith("_grid")) {
        if (!["foxglove::RawImage", "foxglove::Grid"].includes(ch.schemaName)) fail(`${ch.topic}: schema ${ch.schemaName}`);
        else foxgloveReaders.set(ch.id, new MessageReader(ch.schemaName, parseIDL(foxgloveIdl(ch.schemaName))));
      }
    }
    subscribedKinds.add(kind);
    kinds.set(client.subscribe(ch.id), { kind, channel: ch });
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const s = kinds.get(subscriptionId);
  if (!s) return;
  if (garbageSentAt !== null) ++messagesAfterGarbage;
  let m;
  if (s.channel.encoding === "cdr") m = readers.get(s.channel.id).readMessage(data);
  else m = JSON.parse(new TextDecoder().decode(data));
  const theirs = foxgloveReaders.get(s.channel.id);
  if (theirs && !isDeepStrictEqual(theirs.readMessage(data), m)) fail(`${s.channel.topic}: Foxglove's IDL decodes it otherwise than the advertised one`);
  const stamp = m.header ? BigInt(m.header.stamp_ns) : BigInt(m.timestamp.sec) * 1000000000n + BigInt(m.timestamp.nsec);
  const map = received[s.kind];
  if (map.size < 400) map.set(stamp, m);
});

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A foxglove.Grid's field as numbers.
function gridField(g, name) {
  const f = g.fields.find((x) => x.name === name);
  if (!f) return undefined;
  const b = g.data, dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
  const rows = b.length / g.row_stride, out = [];
  for (let r = 0; r < rows; ++r)
    for (let c = 0; c < g.column_count; ++c) {
      const at = r * g.row_stride + c * g.cell_stride + f.offset;
      out.push(f.type === 1 ? dv.getUint8(at) : dv.getFloat32(at, true));
    }
  return out;
}

// A map's confidence as its view carries it: a byte, 255 for 1, rounded half up (the product in double, as the bridge takes it).
const in255ths = (v) => Array.from(v, (c) => Math.round(255 * Math.min(1, Math.max(0, c))));

function sameArray(a, b) {
  if (!a || !b || a.length !== b.length) return false;
  for (let i = 0; i < a.length; ++i) if (a[i] !== b[i]) return false;
  return true;
}

// Pairs of (CDR message, view) of one stamp.
function pairs(cdrKind, viewKind) {
  const out = [];
  for (const [stamp, view] of received[viewKind]) if (received[cdrKind].has(stamp)) out.push([received[cdrKind].get(stamp), view]);
  return out;
}

function checkGrid(cdr, g, what, fields) {
  const info = cdr.info;
  if (g.column_count !== info.width || g.cell_size.x !== info.resolution || g.pose.position.x !== info.origin_x ||
      g.pose.position.y !== info.origin_y || g.frame_id !== "world")
    return fail(`${what}: the grid's geometry differs from the message's`);
  if (g.data.length / g.row_stride !== info.height) fail(`${what}: ${g.data.length / g.row_stride} rows, not ${info.height}`);
  for (const [field, values] of fields) if (!sameArray(gridField(g, field), Array.from(values))) fail(`${what}: field ${field} differs from the message`);
}

// 1. Hostile clients beside us, once we are subscribed.
async function hostile() {
  // Garbage of every kind from our own connection: each answered with a status error.
  garbageSentAt = Date.now();
  ws.send("this is not JSON");
  ws.send(Buffer.from([1, 2, 3, 4]));
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 777, channelId: 999999 }] }));
  ws.send(JSON.stringify({ op: "frobnicate" }));
  ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [4242] }));
  ws.send(JSON.stringify({ op: "subscribe" }));
  // A client that hangs up in the middle of its handshake, and one in the middle of a frame.
  const u = new URL(url);
  const half = net.connect(Number(u.port), u.hostname, () => { half.write("GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n"); setTimeout(() => half.destroy(), 200); });
  half.on("error", () => {});
  const mid = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  mid.on("open", () => { mid._socket.write(Buffer.from([0x81, 0xfe, 0x10, 0x00, 1, 2, 3, 4, 65, 66])); mid._socket.destroy(); });
  mid.on("error", () => {});
  // A client that subscribes to the big channels and then never reads again.
  slowSince = Date.now();
  const slow = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  slow.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    const subs = m.channels.filter((c) => /(rgbd|frames)(\/image)?$/.test(c.topic)).map((c) => ({ id: c.id, channelId: c.id }));
    if (subs.length) { slow.send(JSON.stringify({ op: "subscribe", subscriptions: subs })); slow._socket.pause(); }
  });
  slow.on("error", () => {});
}

await new Promise((resolve, reject) => { ws.on("open", resolve); ws.on("error", reject); });
const deadline = Date.now() + seconds * 1000;
while (Date.now() < deadline && subscribedKinds.size < wanted.length) await sleep(100);
if (subscribedKinds.size < wanted.length)
  fail(`channels never advertised: ${wanted.map(([, k]) => k).filter((k) => !subscribedKinds.has(k)).join(", ")}`);
await hostile();
const enough = () => pairs("probe_cdr", "probe_image").length >= 10 && pairs("rgbd_cdr", "rgbd_image").length >= 3 &&
  pairs("occupancy_cdr", "occupancy_grid").length >= 3 && pairs("semantic_cdr", "semantic_grid").length >= 3 &&
  pairs("loss_cdr", "loss_grid").length >= 1 && pairs("pose_cdr", "pose_tf").length >= 3;
while (Date.now() < deadline && !enough()) await sleep(200);
// The client that stopped reading stays connected 3 s at least: long enough
// to fill its socket's buffers (tens of MB a second go to it), so that the
// bridge must drop for it while it serves us.
while (Date.now() < Math.min(deadline, slowSince + 3000)) await sleep(100);

// 2. Checks.
if (!serverName) fail("no serverInfo");
for (const m of received.probe_cdr.values()) { const why = checkFrame(m); if (why) fail("probe CDR " + why); }
for (const [cdr, img] of pairs("probe_cdr", "probe_image")) {
  if (img.encoding !== "rgb8" || img.width !== cdr.width || img.height !== cdr.height || img.step !== 3 * cdr.width) fail("probe image: wrong geometry");
  if (!sameArray(img.data, cdr.rgb)) fail(`probe image of frame ${cdr.header.seq}: pixels differ from the probe's`);
}
for (const [cdr, img] of pairs("rgbd_cdr", "rgbd_image")) if (!sameArray(img.data, cdr.rgb)) fail(`camera image ${cdr.header.seq}: pixels differ from the RgbdFrame's`);
for (const [cdr, g] of pairs("occupancy_cdr", "occupancy_grid")) {
  checkGrid(cdr, g, `occupancy ${cdr.header.seq}`, [["occupancy", cdr.cells], ["confidence", in255ths(cdr.confidence)]]);
  if (!Array.from(cdr.cells).every((c) => c === 0 || c === 100 || c === 255)) fail(`occupancy ${cdr.header.seq}: a cell neither free, occupied nor unknown`);
}
for (const [cdr, g] of pairs("semantic_cdr", "semantic_grid")) checkGrid(cdr, g, `semantic ${cdr.header.seq}`, [["category", cdr.category], ["confidence", in255ths(cdr.confidence)]]);
for (const [cdr, g] of pairs("loss_cdr", "loss_grid")) {
  const fields = [["loss", cdr.values]];
  if (cdr.probability.length) fields.push(["probability", cdr.probability]);
  checkGrid(cdr, g, `loss map ${cdr.header.seq}`, fields);
}
for (const [cdr, tf] of pairs("pose_cdr", "pose_tf"))
  if (tf.translation.x !== cdr.x || tf.translation.y !== cdr.y || Math.abs(tf.rotation.z - Math.sin(cdr.yaw / 2)) > 1e-12 ||
      tf.parent_frame_id !== "world" || tf.child_frame_id !== "base_link") fail(`pose ${cdr.header.seq}: the transform differs`);
if (statusErrors < 6) fail(`${statusErrors} status errors for 6 bad client messages`);
if (messagesAfterGarbage < 10) fail(`only ${messagesAfterGarbage} messages after the garbage`);
const counts = Object.fromEntries(Object.entries(received).map(([k, v]) => [k, v.size]));
const paired = {
  probe: pairs("probe_cdr", "probe_image").length, camera: pairs("rgbd_cdr", "rgbd_image").length,
  occupancy: pairs("occupancy_cdr", "occupancy_grid").length, semantic: pairs("semantic_cdr", "semantic_grid").length,
  loss_map: pairs("loss_cdr", "loss_grid").length, pose: pairs("pose_cdr", "pose_tf").length,
};
if (!enough()) fail(`too few pairs of a message and its view within ${seconds} s: ${JSON.stringify(paired)} (received ${JSON.stringify(counts)})`);
if (failures.length) {
  console.log("FAIL:\n  " + failures.join("\n  "));
  process.exit(1);
}
console.log(`foxglove ok: server '${serverName}'; pairs of message and view equal: ${JSON.stringify(paired)}; ` +
  `${statusErrors} status errors for 6 bad messages, ${messagesAfterGarbage} messages after them`);
process.exit(0);
