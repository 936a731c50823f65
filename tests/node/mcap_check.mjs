// Opens avfed's MCAP files with the official TypeScript reader (@mcap/core), checks counts,
// metadata and payload bytes, checks that a crash-cut copy yields its complete chunks through
// McapStreamReader, and decodes every payload with @foxglove/omgidl-serialization from the
// file's own omgidl schema, comparing each value with what `avfed mcap export --csv` printed.
//
// usage: node mcap_check.mjs FIXTURE_DIR      (written by mcap_node_fixture)
// exit 0 pass, 1 fail, 77 skipped (node_modules not installed: run `npm ci` in tests/node)
import { readFile } from "node:fs/promises";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);
let McapIndexedReader, McapStreamReader, fzstd, parseIDL, MessageReader;
try {
  require.resolve("@mcap/core", { paths: [here] });
  ({ McapIndexedReader, McapStreamReader } = await import("@mcap/core"));
  fzstd = await import("fzstd");
  ({ parseIDL } = await import("@foxglove/omgidl-parser"));
  ({ MessageReader } = await import("@foxglove/omgidl-serialization"));
} catch (e) {
  console.log(`SKIP: node packages missing (run 'npm ci' in ${here}): ${e.message}`);
  process.exit(SKIP);
}

const dir = process.argv[2];
if (!dir) {
  console.error("usage: node mcap_check.mjs FIXTURE_DIR");
  process.exit(2);
}

let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures += 1;
    if (failures <= 30) console.error(`FAIL: ${what}`);
  }
}

const decompressHandlers = {
  zstd: (buffer, decompressedSize) => {
    const out = fzstd.decompress(buffer);
    if (BigInt(out.length) !== decompressedSize) throw new Error(`zstd gave ${out.length} bytes, want ${decompressedSize}`);
    return out;
  },
};

function readableOf(bytes) {
  return {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => {
      if (offset + size > BigInt(bytes.length)) throw new Error("read past end");
      return bytes.subarray(Number(offset), Number(offset + size));
    },
  };
}

const hex = (u8) => Buffer.from(u8.buffer, u8.byteOffset, u8.byteLength).toString("hex");
const expected = JSON.parse(await readFile(join(dir, "expected.json"), "utf8"));
const full = new Uint8Array(await readFile(join(dir, "run.mcap")));
const cut = new Uint8Array(await readFile(join(dir, "run_cut.mcap")));

// ---- 1. McapIndexedReader on the complete file ----
const reader = await McapIndexedReader.Initialize({ readable: readableOf(full), decompressHandlers });
check(reader.header.profile === "", `profile is "${reader.header.profile}"`);
check(reader.statistics !== undefined, "Statistics record present");
check(reader.statistics.messageCount === BigInt(expected.messageCount),
  `statistics.messageCount ${reader.statistics.messageCount} != ${expected.messageCount}`);
check(reader.chunkIndexes.length === reader.statistics.chunkCount, "one ChunkIndex per chunk");
const topicOf = new Map([...reader.channelsById].map(([id, ch]) => [id, ch.topic]));
for (const [id, count] of reader.statistics.channelMessageCounts) {
  check(count === BigInt(expected.counts[topicOf.get(id)]), `count of ${topicOf.get(id)}: ${count}`);
}
for (const ch of reader.channelsById.values()) {
  check(ch.messageEncoding === "cdr", `${ch.topic} message encoding ${ch.messageEncoding}`);
  const schema = reader.schemasById.get(ch.schemaId);
  check(schema && schema.encoding === "omgidl", `${ch.topic} schema encoding`);
  check(ch.metadata.get("topic") === ch.topic, `${ch.topic} metadata topic`);
}

const byKey = new Map(expected.messages.map((m) => [`${m.topic}#${m.sequence}`, m]));
let indexedCount = 0;
let lastLogTime = -1n;
const decoded = new Map(); // topic -> array of {sequence, logTime, publishTime, value}
const readers = new Map();
for await (const msg of reader.readMessages({ validateCrcs: true })) {
  indexedCount += 1;
  const topic = topicOf.get(msg.channelId);
  const want = byKey.get(`${topic}#${msg.sequence}`);
  check(want !== undefined, `unexpected message ${topic}#${msg.sequence}`);
  if (!want) continue;
  check(hex(msg.data) === want.data, `payload bytes of ${topic}#${msg.sequence}`);
  check(msg.logTime === BigInt(want.logTime), `logTime of ${topic}#${msg.sequence}`);
  check(msg.publishTime === BigInt(want.publishTime), `publishTime of ${topic}#${msg.sequence}`);
  check(msg.logTime >= lastLogTime, "indexed messages in log time order");
  lastLogTime = msg.logTime;
  if (!readers.has(msg.channelId)) {
    const schema = reader.schemasById.get(reader.channelsById.get(msg.channelId).schemaId);
    const text = new TextDecoder().decode(schema.data);
    readers.set(msg.channelId, new MessageReader(schema.name, parseIDL(text)));
  }
  const value = readers.get(msg.channelId).readMessage(msg.data);
  if (!decoded.has(topic)) decoded.set(topic, []);
  decoded.get(topic).push({ sequence: msg.sequence, logTime: msg.logTime, publishTime: msg.publishTime, value });
}
check(indexedCount === expected.messageCount, `indexed reader yielded ${indexedCount} of ${expected.messageCount}`);

let metadataCount = 0;
for await (const m of reader.readMetadata({ name: "avfed.run" })) {
  metadataCount += 1;
  if (expected.recorded) {
    // Written by the recorder federate: its start record names it and the scenario.
    check((m.metadata.get("recorder_version") ?? "").startsWith("avfed-recorder"), "metadata recorder_version");
    check((m.metadata.get("scenario_text") ?? "").includes("[federates."), "metadata scenario_text");
  } else {
    check(m.metadata.get("digest") === "0x0123456789abcdef", "metadata digest");
    check(m.metadata.get("vendors") === "cyclone,fastdds", "metadata vendors");
  }
}
check(metadataCount === 1, `metadata records: ${metadataCount}`);
if (expected.recorded) {
  let ends = 0;
  for await (const m of reader.readMetadata({ name: "avfed.run.end" })) {
    ends += 1;
    check(/^[0-9a-f]{16}$/.test(m.metadata.get("run_digest") ?? ""), "avfed.run.end run_digest");
    check(m.metadata.get("messages") === String(expected.messageCount), "avfed.run.end message count");
  }
  check(ends === 1, `avfed.run.end records: ${ends}`);
}

// ---- 2. McapStreamReader on the complete file and on the crash-cut copy ----
function streamCount(bytes, chunkSize) {
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  let messages = 0;
  let sawFooter = false;
  for (let off = 0; off < bytes.length; off += chunkSize) {
    stream.append(bytes.subarray(off, Math.min(bytes.length, off + chunkSize)));
    for (let rec; (rec = stream.nextRecord()); ) {
      if (rec.type === "Message") messages += 1;
      if (rec.type === "Footer") sawFooter = true;
    }
  }
  return { messages, done: stream.done(), sawFooter };
}
const whole = streamCount(full, 4096);
check(whole.messages === expected.messageCount, `stream reader: ${whole.messages} messages`);
check(whole.done && whole.sawFooter, "stream reader reaches the footer");
const partial = streamCount(cut, 1000);
check(partial.messages === expected.cutMessageCount,
  `stream reader on the cut file: ${partial.messages} messages, avfed reader: ${expected.cutMessageCount}`);
check(!partial.done, "stream reader knows the cut file is not done");
check(partial.messages > 0 && partial.messages < expected.messageCount, "cut file keeps some but not all messages");
let indexedRefusedCut = false;
try {
  await McapIndexedReader.Initialize({ readable: readableOf(cut), decompressHandlers });
} catch {
  indexedRefusedCut = true;
}
check(indexedRefusedCut, "indexed reader refuses the cut file (no footer)");

// ---- 2b. the recovered copy of the cut file opens with the indexed reader ----
const recoveredBytes = new Uint8Array(await readFile(join(dir, "run_recovered.mcap")));
const recovered = await McapIndexedReader.Initialize({ readable: readableOf(recoveredBytes), decompressHandlers });
check(recovered.statistics.messageCount === BigInt(expected.cutMessageCount),
  `recovered file: Statistics says ${recovered.statistics.messageCount}, want ${expected.cutMessageCount}`);
let recoveredCount = 0;
const recoveredTopic = new Map([...recovered.channelsById].map(([id, ch]) => [id, ch.topic]));
for await (const msg of recovered.readMessages({ validateCrcs: true })) {
  recoveredCount += 1;
  const want = byKey.get(`${recoveredTopic.get(msg.channelId)}#${msg.sequence}`);
  check(want && hex(msg.data) === want.data, `recovered payload ${recoveredTopic.get(msg.channelId)}#${msg.sequence}`);
}
check(recoveredCount === expected.cutMessageCount, `recovered file yields ${recoveredCount}`);

// ---- 3. omgidl-serialization values == avfed mcap export CSV ----
function parseCsv(text) {
  const rows = [];
  let row = [];
  let field = "";
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') {
        field += '"';
        i++;
      } else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") {
      row.push(field);
      field = "";
    } else if (c === "\n") {
      row.push(field);
      rows.push(row);
      row = [];
      field = "";
    } else field += c;
  }
  if (field !== "" || row.length) {
    row.push(field);
    rows.push(row);
  }
  return rows;
}

function flatten(value, prefix, out) {
  if (value === null || value === undefined) {
    out.push([prefix, value]);
  } else if (ArrayBuffer.isView(value) || Array.isArray(value)) {
    for (let i = 0; i < value.length; i++) flatten(value[i], `${prefix}[${i}]`, out);
  } else if (typeof value === "object") {
    for (const [k, v] of Object.entries(value)) flatten(v, prefix ? `${prefix}.${k}` : k, out);
  } else {
    out.push([prefix, value]);
  }
  return out;
}

function sameValue(text, v) {
  switch (typeof v) {
    case "bigint": return BigInt(text) === v;
    case "boolean": return (text === "1") === v;
    case "string": return text === v;
    case "number": {
      const n = Number(text);
      return n === v || Math.fround(n) === v || (Number.isNaN(n) && Number.isNaN(v));
    }
    default: return false;
  }
}

let compared = 0;
for (const [topic, file] of Object.entries(expected.csv)) {
  const rows = parseCsv(await readFile(join(dir, "csv", file), "utf8"));
  const header = rows[0];
  const body = rows.slice(1);
  const msgs = decoded.get(topic) ?? [];
  check(body.length === msgs.length, `${topic}: CSV has ${body.length} rows, reader ${msgs.length}`);
  for (let r = 0; r < Math.min(body.length, msgs.length); r++) {
    const row = body[r];
    const m = msgs[r];
    check(BigInt(row[0]) === m.logTime && BigInt(row[1]) === m.publishTime && Number(row[2]) === m.sequence,
      `${topic} row ${r}: times/sequence`);
    const fields = flatten(m.value, "", []);
    check(fields.length === header.length - 3, `${topic}: ${fields.length} decoded fields, CSV has ${header.length - 3}`);
    for (let c = 0; c < fields.length; c++) {
      const [name, v] = fields[c];
      check(name === header[c + 3], `${topic}: column ${c + 3} is '${header[c + 3]}', decoder says '${name}'`);
      check(sameValue(row[c + 3], v), `${topic} row ${r} ${name}: CSV '${row[c + 3]}' vs decoded ${String(v)}`);
      compared += 1;
    }
  }
}
check(compared > (expected.recorded ? 2000 : 6000), `compared ${compared} values`);

if (failures) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log(
  `OK: ${indexedCount} messages via McapIndexedReader, ${whole.messages} via McapStreamReader, cut file ` +
    `${partial.messages} (= avfed ${expected.cutMessageCount}; recovered copy ${recoveredCount} via the indexed ` +
    `reader), ${compared} decoded values equal to the CSV export`,
);
