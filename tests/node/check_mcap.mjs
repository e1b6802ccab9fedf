// Reads an MCAP file of `dafctl record` with @mcap/core (Foxglove's reader,
// both the streaming and the indexed one, CRCs checked) and decodes every
// message with the OMG IDL schema the file holds (@foxglove/omgidl-parser,
// @foxglove/omgidl-serialization). For the probe source's topics every
// message is checked against its formula and every number 0..N-1 must be there.
//   node check_mcap.mjs FILE --expect frames=20,poses=100,audio=2
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { checkerFor } from "./probe_pattern.mjs";

const [file, flag, expectArg] = process.argv.slice(2);
if (!file || flag !== "--expect") {
  console.error("usage: node check_mcap.mjs FILE --expect frames=N,poses=N,audio=N");
  process.exit(2);
}
const expected = Object.fromEntries(expectArg.split(",").map((kv) => kv.split("=")).map(([k, v]) => [k, Number(v)]));
const failures = [];
const fail = (what) => failures.push(what);

// 1. The streaming reader: every record in file order.
const bytes = fs.readFileSync(file);
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const schemas = new Map(), channels = new Map(), streamed = [];
let sawDataEnd = false, sawFooter = false;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Schema") schemas.set(r.id, r);
  else if (r.type === "Channel") channels.set(r.id, r);
  else if (r.type === "Message") streamed.push(r);
  else if (r.type === "DataEnd") sawDataEnd = true;
  else if (r.type === "Footer") sawFooter = true;
}
if (!stream.done()) fail("the streaming reader did not reach the end of the file");
if (!sawDataEnd || !sawFooter) fail("no Data End or no Footer record");

// 2. The indexed reader: the summary, the chunk and message indexes.
const handle = fs.openSync(file, "r");
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => {
    const out = new Uint8Array(Number(size));
    fs.readSync(handle, out, 0, Number(size), Number(offset));
    return out;
  },
};
const indexed = await McapIndexedReader.Initialize({ readable });
let indexedCount = 0;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  void m;
  ++indexedCount;
}
if (indexedCount !== streamed.length) fail(`the indexed reader read ${indexedCount} messages, the streaming one ${streamed.length}`);
const stats = indexed.statistics;
if (!stats || Number(stats.messageCount) !== streamed.length) fail(`statistics say ${stats?.messageCount} messages, the file holds ${streamed.length}`);

// 3. Every message decoded with its channel's schema and checked.
const seen = new Map();
const readers = new Map();
for (const [id, ch] of channels) {
  const schema = schemas.get(ch.schemaId);
  if (!schema) { fail(`channel ${ch.topic}: no schema`); continue; }
  if (schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr") fail(`channel ${ch.topic}: ${ch.messageEncoding} with ${schema.encoding}`);
  readers.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
}
for (const m of streamed) {
  const ch = channels.get(m.channelId);
  const check = checkerFor(ch.topic);
  const reader = readers.get(m.channelId);
  if (!check || !reader) continue;
  const msg = reader.readMessage(m.data);
  const why = check(msg);
  if (why) fail(`${ch.topic}: ${why}`);
  const kind = ch.topic.split("/").pop();
  if (!seen.has(kind)) seen.set(kind, new Set());
  seen.get(kind).add(msg.header.seq);
}
for (const [kind, n] of Object.entries(expected)) {
  const got = seen.get(kind) ?? new Set();
  for (let i = 0; i < n; ++i) if (!got.has(i)) { fail(`${kind}: number ${i} of ${n} is missing`); break; }
  if (got.size !== n) fail(`${kind}: ${got.size} distinct messages, expected ${n}`);
}
if (failures.length) {
  console.log("FAIL:\n  " + failures.slice(0, 20).join("\n  "));
  process.exit(1);
}
console.log(`mcap ok: ${streamed.length} messages on ${channels.size} channels, read by the streaming and the indexed reader, ` +
  `every probe message intact (${Object.entries(expected).map(([k, n]) => `${k} ${n}`).join(", ")})`);
