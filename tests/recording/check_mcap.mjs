// An independent reader of the recordings (issue 26): the MCAP, OMG IDL and
// CDR libraries of Foxglove's viewer, none of this project's code.
//
//   node check_mcap.mjs FILE.mcap [--partial]
//
// Reads FILE linearly (every chunk, decompressed, CRC-checked by the
// library) and, unless --partial (a recording killed before its summary),
// through its summary and indexes as a viewer seeking in it does; decodes
// every message with the IDL its channel names. Prints one JSON object:
//   {complete, chunks (from the index), messages, statistics_messages, channels: {topic:
//    {count, indexed_count, schema, first_log_time, last_log_time,
//     head_publish_times: [the first 8],
//     sums: {field: sum of that top-level number}, abs_sums: {... of its
//     magnitude}, first: {decoded}}},
//    problems: [...]}
// and exits 1 if any problem was found.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { readFileSync } from "node:fs";

const args = process.argv.slice(2);
const file = args.find((a) => !a.startsWith("--"));
const partial = args.includes("--partial");
if (!file) {
  console.error("usage: node check_mcap.mjs FILE.mcap [--partial]");
  process.exit(2);
}

const bytes = readFileSync(file);
const decompressHandlers = await loadDecompressHandlers();
const problems = [];
const schemas = new Map();
const channels = new Map();
const readers = new Map();
const out = { file, complete: false, chunks: null, messages: 0, statistics_messages: null, channels: {}, problems };

function readerFor(channel) {
  if (readers.has(channel.id)) return readers.get(channel.id);
  const schema = schemas.get(channel.schemaId);
  let reader = null;
  if (!schema) {
    problems.push(`channel ${channel.topic}: no schema ${channel.schemaId}`);
  } else if (schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
    problems.push(`channel ${channel.topic}: schema ${schema.encoding}, messages ${channel.messageEncoding}`);
  } else {
    try {
      const text = new TextDecoder().decode(schema.data);
      reader = new MessageReader(schema.name, parseIDL(text));
    } catch (e) {
      problems.push(`schema ${schema.name}: ${e.message}`);
    }
  }
  readers.set(channel.id, reader);
  return reader;
}

function plain(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  return value;
}

function entry(topic) {
  if (!out.channels[topic]) {
    out.channels[topic] = { count: 0, indexed_count: null, schema: null, first_log_time: null, last_log_time: null,
                            head_publish_times: [], sums: {}, abs_sums: {}, first: null };
  }
  return out.channels[topic];
}

function take(message) {
  const channel = channels.get(message.channelId);
  if (!channel) {
    problems.push(`message on unknown channel ${message.channelId}`);
    return;
  }
  const e = entry(channel.topic);
  e.count += 1;
  const t = message.logTime.toString();
  if (e.first_log_time === null) e.first_log_time = t;
  if (e.head_publish_times.length < 8) e.head_publish_times.push(message.publishTime.toString());
  e.last_log_time = t;
  const reader = readerFor(channel);
  if (!reader) return;
  let decoded;
  try {
    decoded = reader.readMessage(message.data);
  } catch (err) {
    if (problems.length < 20) problems.push(`${channel.topic} message ${e.count}: ${err.message}`);
    return;
  }
  if (e.first === null) e.first = plain(decoded);
  for (const [k, v] of Object.entries(decoded)) {
    const x = typeof v === "number" ? v : typeof v === "bigint" ? Number(v) : null;
    if (x === null) continue;
    e.sums[k] = (e.sums[k] ?? 0) + x;
    e.abs_sums[k] = (e.abs_sums[k] ?? 0) + Math.abs(x);
  }
}

// Linear: every record from the start, as a viewer streams a file.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
try {
  for (let record; (record = stream.nextRecord()); ) {
    switch (record.type) {
      case "Schema":
        schemas.set(record.id, record);
        break;
      case "Channel":
        channels.set(record.id, record);
        entry(record.topic).schema = schemas.get(record.schemaId)?.name ?? null;
        break;
      case "Message":
        out.messages += 1;
        take(record);
        break;
      case "Footer":
        out.complete = true;
        break;
      default:
        break;
    }
  }
} catch (err) {
  problems.push(`linear read: ${err.message}`);
}
if (!stream.done() && !partial) problems.push("linear read: the file does not end with a footer and magic");

// Indexed: the summary, the statistics and every chunk's message index.
if (!partial) {
  try {
    const readable = {
      size: async () => BigInt(bytes.length),
      read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
    };
    const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    out.statistics_messages = Number(indexed.statistics?.messageCount ?? -1n);
    out.chunks = indexed.chunkIndexes.length;
    const counts = new Map();
    let last = -1n;
    for await (const m of indexed.readMessages()) {
      const topic = indexed.channelsById.get(m.channelId).topic;
      counts.set(topic, (counts.get(topic) ?? 0) + 1);
      if (m.logTime < last) problems.push("indexed read: messages out of log-time order");
      last = m.logTime;
    }
    for (const [topic, e] of Object.entries(out.channels)) {
      e.indexed_count = counts.get(topic) ?? 0;
      if (e.indexed_count !== e.count) problems.push(`${topic}: ${e.count} read linearly, ${e.indexed_count} indexed`);
      const stat = indexed.statistics?.channelMessageCounts;
      for (const [id, ch] of indexed.channelsById) {
        if (ch.topic === topic && stat && Number(stat.get(id) ?? 0n) !== e.count) {
          problems.push(`${topic}: statistics say ${stat.get(id)}, the file holds ${e.count}`);
        }
      }
    }
    if (out.statistics_messages !== out.messages) {
      problems.push(`statistics say ${out.statistics_messages} messages, the file holds ${out.messages}`);
    }
  } catch (err) {
    problems.push(`indexed read: ${err.message}`);
  }
}

process.stdout.write(JSON.stringify(out, null, 1) + "\n");
process.exit(problems.length === 0 ? 0 : 1);
