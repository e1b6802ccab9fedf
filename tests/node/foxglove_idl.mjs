// Foxglove's own OMG IDL of one of its schemas ("foxglove::Grid"), made by
// Foxglove's generator in @foxglove/schemas with every included type, to
// decode the bridge's views as Foxglove itself would: an independent check
// that the IDL the bridge advertises, and its CDR, are Foxglove's.
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { foxgloveMessageSchemas, foxgloveEnumSchemas } = require("@foxglove/schemas/internal");
const { generateOmgIdl } = require("@foxglove/schemas/dist/internal/generateOmgIdl.js");

// The package generates no Time.idl (a built-in there): foxglove-sdk's
// schemas/omgidl/foxglove/Time.idl, as its FlatBuffers twin (TIME_FB) also has it.
const TIME = "module foxglove {\nstruct Time {\n  uint32 sec;\n  uint32 nsec;\n};\n};\n";

export function foxgloveIdl(schemaName) {
  const done = new Set(), parts = [];
  const add = (name) => {
    if (done.has(name)) return;
    done.add(name);
    if (name === "Time") return parts.push(TIME);
    const schema = foxgloveMessageSchemas[name] ?? foxgloveEnumSchemas[name];
    if (!schema) throw new Error(`Foxglove has no schema ${name}`);
    const idl = generateOmgIdl(schema);
    for (const [, dep] of idl.matchAll(/#include "foxglove\/(\w+)\.idl"/g)) add(dep);
    parts.push(idl.replace(/#include .*\n/g, ""));  // after what it includes
  };
  add(schemaName.replace(/^foxglove::/, ""));
  return parts.join("\n");
}
