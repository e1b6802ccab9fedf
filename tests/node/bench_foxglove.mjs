// A benchmark client of `dafctl foxglove`: subscribes to the channels whose
// topics match --subscribe (regular expressions, comma-separated; "all" for
// every channel), reads for --seconds, and reports per channel the messages,
// bytes and the latency the bridge adds (this client's receipt minus the
// Message Data timestamp, the bridge's receipt from DDS: one clock, one
// machine). For the --camera channel, published at --hz, it counts the
// frames lost: the gaps in the frames' own stamps.
//   node bench_foxglove.mjs ws://127.0.0.1:PORT --seconds 25 --subscribe 'frames/image$,grid$' --camera 'frames/image$' --hz 30 --json out.json
import fs from "node:fs";
import WebSocket from "ws";
import pkg from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const { FoxgloveClient } = pkg;
const arg = (name, fallback) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : fallback; };
const url = process.argv[2], seconds = Number(arg("--seconds", 20)), hz = Number(arg("--hz", 30));
const patterns = arg("--subscribe", "all") === "all" ? [/./] : arg("--subscribe").split(",").map((p) => new RegExp(p));
const camera = arg("--camera") ? new RegExp(arg("--camera")) : null;
const nowNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const subs = new Map(), stats = new Map(), readers = new Map();
client.on("advertise", (channels) => {
  for (const ch of channels) {
    if (!patterns.some((p) => p.test(ch.topic)) || [...subs.values()].some((s) => s.id === ch.id)) continue;
    subs.set(client.subscribe(ch.id), ch);
    if (ch.encoding === "cdr") readers.set(ch.id, new MessageReader(ch.schemaName, parseIDL(ch.schema)));
    stats.set(ch.topic, { messages: 0, bytes: 0, latency_ms: [], stamps: [] });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const ch = subs.get(subscriptionId);
  const s = stats.get(ch.topic);
  s.messages++;
  s.bytes += data.byteLength;
  s.latency_ms.push(Number(nowNs() - timestamp) / 1e6);
  if (camera && camera.test(ch.topic)) {
    const reader = readers.get(ch.id);  // decoded, as a viewer must
    const m = reader ? reader.readMessage(data) : JSON.parse(new TextDecoder().decode(data));
    s.stamps.push(m.timestamp.sec * 1e9 + m.timestamp.nsec);
  }
});
await new Promise((r) => setTimeout(r, seconds * 1000));

const quantile = (a, q) => { if (!a.length) return null; const b = [...a].sort((x, y) => x - y); return b[Math.min(b.length - 1, Math.floor(q * b.length))]; };
const report = { seconds, channels: {} };
for (const [topic, s] of stats) {
  const r = { messages: s.messages, megabytes: s.bytes / 1e6, latency_ms_median: quantile(s.latency_ms, 0.5),
              latency_ms_p95: quantile(s.latency_ms, 0.95), latency_ms_max: quantile(s.latency_ms, 1) };
  if (s.stamps.length > 1) {
    // Frames lost: the gaps between consecutive stamps, in periods.
    const period = 1e9 / hz;
    let lost = 0;
    for (let i = 1; i < s.stamps.length; ++i) lost += Math.max(0, Math.round((s.stamps[i] - s.stamps[i - 1]) / period) - 1);
    r.frames_received = s.stamps.length;
    r.frames_lost = lost;
    r.lost_per_30 = (30 * lost) / (lost + s.stamps.length);
  }
  report.channels[topic] = r;
}
const text = JSON.stringify(report, null, 2);
if (arg("--json")) fs.writeFileSync(arg("--json"), text + "\n");
console.log(text);
process.exit(0);
