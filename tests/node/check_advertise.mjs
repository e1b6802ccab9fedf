// Clients on Foxglove's protocol library that connect, again and again, to
// a server whose channels are being added meanwhile (test_foxglove_server):
// each must get serverInfo, then every channel once, numbered 1, 2, 3, ...
// with none missing or doubled, and never lose its connection.
//   node check_advertise.mjs ws://127.0.0.1:PORT CONNECTIONS FINAL_CHANNELS
import WebSocket from "ws";
import pkg from "@foxglove/ws-protocol";

const { FoxgloveClient } = pkg;
const [url, connections, finalChannels] = [process.argv[2], Number(process.argv[3]), Number(process.argv[4])];
const failures = [];

function one(i, waitForAll) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const ids = [];
    let info = false, done = false;
    const finish = (why) => {
      if (done) return;
      done = true;
      if (why) failures.push(`connection ${i}: ${why}`);
      const sorted = [...ids].sort((a, b) => a - b);
      if (new Set(ids).size !== ids.length) failures.push(`connection ${i}: a channel advertised twice`);
      for (let k = 0; k < sorted.length; ++k) if (sorted[k] !== k + 1) { failures.push(`connection ${i}: channel ${k + 1} missing`); break; }
      if (waitForAll && ids.length !== finalChannels) failures.push(`connection ${i}: ${ids.length} channels, expected ${finalChannels}`);
      ws.close();
      resolve();
    };
    client.on("serverInfo", () => { info = true; });
    client.on("advertise", (channels) => {
      if (!info) failures.push(`connection ${i}: advertise before serverInfo`);
      for (const c of channels) ids.push(c.id);
      if (waitForAll && ids.length >= finalChannels) finish();
    });
    client.on("close", () => finish("closed by the server"));
    client.on("error", (e) => finish("error " + e));
    setTimeout(() => finish(waitForAll ? "timed out" : undefined), waitForAll ? 20000 : 300 + 20 * i);
  });
}

// Connections while the channels are being added, then one after.
await Promise.all(Array.from({ length: connections }, (_, i) => new Promise((r) => setTimeout(() => one(i, false).then(r), 40 * i))));
await new Promise((r) => setTimeout(r, 1000));
await one(connections, true);
if (failures.length) {
  console.log("FAIL:\n  " + failures.slice(0, 20).join("\n  "));
  process.exit(1);
}
console.log(`advertise ok: ${connections + 1} connections, each every channel once in order`);
process.exit(0);
