// Reads an MCAP file with the reference implementation (@mcap/core, with @mcap/support's
// decompressors) and checks it as Foxglove would open it:
//   - the stream reader parses every record, checking each chunk's CRC; the file starts with
//     its header and ends with data end, summary, summary offsets and footer;
//   - the data section's and the summary's CRCs (@foxglove/crc, the reader's own CRC) match;
//   - the indexed reader opens it by its summary; the messages it reads by the chunk and message
//     indexes are those the stream holds, and the statistics count them per channel;
//   - every message parses as JSON and is valid against its schema: @foxglove/schemas' own JSON
//     Schema for foxglove.* (ajv), the file's schema record for the others.
// usage: node mcap_check.cjs FILE [REQUIRED_TOPIC...]; prints a JSON summary; exit 1 on a failure.
"use strict";
const fs = require("fs");
const path = require("path");
const modules = process.env.INTERCEPTOR_NODE_MODULES || path.join(__dirname, "../../tools/oracles/node_modules");
const need = (m) => require(path.join(modules, m));
const { McapStreamReader, McapIndexedReader } = need("@mcap/core");
const { loadDecompressHandlers } = need("@mcap/support");
const { crc32 } = need("@foxglove/crc");
const foxglove = need("@foxglove/schemas/jsonschema");
const Ajv = need("ajv").default;

const failures = [];
const fail = (m) => { if (failures.length < 20) failures.push(m); };

async function main() {
  const [file, ...required] = process.argv.slice(2);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const decompressHandlers = await loadDecompressHandlers();

  // 1. The stream, record by record.
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers, includeChunks: true });
  stream.append(bytes);
  const ops = [];
  const streamCounts = new Map();
  let record;
  let dataEnd;
  let footer;
  while ((record = stream.nextRecord())) {
    ops.push(record.type);
    if (record.type === "Message") streamCounts.set(record.channelId, (streamCounts.get(record.channelId) || 0) + 1);
    if (record.type === "DataEnd") dataEnd = record;
    if (record.type === "Footer") footer = record;
  }
  if (!stream.done()) fail("the stream reader did not reach the end");
  if (ops[0] !== "Header") fail("the first record is " + ops[0]);
  if (ops[ops.length - 1] !== "Footer") fail("the last record is " + ops[ops.length - 1]);
  if (!dataEnd) fail("no data end record");

  // 2. The CRCs the reader leaves to the user. The data section: every byte before the data end
  //    record. The summary: from its start through the footer's summary_offset_start.
  const footerAt = bytes.length - 8 - (1 + 8 + 8 + 8 + 4);
  const view = new DataView(bytes.buffer);
  const summaryStart = Number(view.getBigUint64(footerAt + 9, true));
  const dataEndAt = summaryStart > 0 ? summaryStart - (1 + 8 + 4) : footerAt - (1 + 8 + 4);
  if (bytes[dataEndAt] !== 0x0f) fail("no data end record before the summary");
  else if (crc32(bytes.subarray(0, dataEndAt)) !== dataEnd.dataSectionCrc) fail("data section CRC does not match");
  if (summaryStart > 0 && crc32(bytes.subarray(summaryStart, footerAt + 1 + 8 + 16)) !== footer.summaryCrc)
    fail("summary CRC does not match");

  // 3. The same file through its index.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const stats = reader.statistics;
  if (!stats) fail("no statistics record");
  if (reader.chunkIndexes.length !== ops.filter((o) => o === "Chunk").length)
    fail("chunk indexes do not match the chunks");
  const ajv = new Ajv({ strict: false, allErrors: false });
  const validators = new Map();
  const validator = (schema) => {
    if (!validators.has(schema.id)) {
      const known = schema.name.startsWith("foxglove.") ? foxglove[schema.name.slice("foxglove.".length)] : undefined;
      if (schema.name.startsWith("foxglove.") && !known) fail("no Foxglove schema " + schema.name);
      const own = JSON.parse(new TextDecoder().decode(schema.data));
      validators.set(schema.id, ajv.compile(known || own));
    }
    return validators.get(schema.id);
  };
  const indexCounts = new Map();
  const byTopic = {};
  let last = -1n;
  let ordered = true;
  let invalid = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    indexCounts.set(m.channelId, (indexCounts.get(m.channelId) || 0) + 1);
    if (m.logTime < last) ordered = false;
    last = m.logTime;
    const channel = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    const topic = (byTopic[channel.topic] ||= { schema: schema.name, messages: 0, bytes: 0 });
    topic.messages += 1;
    topic.bytes += m.data.length;
    let message;
    try {
      message = JSON.parse(new TextDecoder().decode(m.data));
    } catch (e) {
      fail(`${channel.topic}: not JSON: ${e.message}`);
      continue;
    }
    const validate = validator(schema);
    if (!validate(message)) {
      invalid += 1;
      fail(`${channel.topic} at ${m.logTime}: ${ajv.errorsText(validate.errors)}`);
    }
  }
  if (!ordered) fail("the indexed reader's messages are not in log time order");
  let total = 0;
  for (const [id, n] of streamCounts) {
    total += n;
    if (indexCounts.get(id) !== n) fail(`channel ${id}: ${n} messages in the stream, ${indexCounts.get(id)} by the index`);
    if (stats && stats.channelMessageCounts.get(id) !== BigInt(n)) fail(`channel ${id}: the statistics count another number`);
  }
  if (stats && stats.messageCount !== BigInt(total)) fail("the statistics count another number of messages");
  for (const t of required) if (!byTopic[t]) fail("no messages on " + t);
  const out = {
    file,
    bytes: bytes.length,
    records: ops.length,
    chunks: reader.chunkIndexes.length,
    messages: total,
    invalid,
    start_ns: stats ? String(stats.messageStartTime) : null,
    end_ns: stats ? String(stats.messageEndTime) : null,
    topics: byTopic,
    failures,
  };
  console.log(JSON.stringify(out, null, 1));
  process.exit(failures.length ? 1 : 0);
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
