#!/usr/bin/env node
// node verify.mjs FILE.mcap
//
// Reads an MCAP file with the official TypeScript implementation (@mcap/core), as a check of
// recorder/mcap that shares no code with it, and prints one JSON object on stdout:
//   {complete, schemas, channels, messages, messages_per_topic, first_log_time, last_log_time,
//    metadata_names}
// With --metadata, also metadata: every Metadata record in file order, as {name, values}.
// Times are uint64 nanoseconds as decimal strings (they do not fit a JSON double); "0" when there
// are no messages. A complete file (closing magic present) is read with McapIndexedReader, and its
// data-section and summary CRCs are recomputed here; any other file with McapStreamReader, which
// stops at the first incomplete record. Chunk CRCs are validated in both. Exit status 1 with a
// message on stderr for any error.
//
// With --seq, also seq_per_topic: for each topic whose messages carry a CDR payload that starts with
// `uint16 robot_id; uint64 seq` (every wmr.idl type but Health and the parameter topics), the seq decoded from the payload
// itself (not the MCAP record's sequence field, which the recorder fills): {messages, distinct,
// min, max, duplicates, first_log_time, last_log_time, log_time_inversions}. A complete lockstep
// recording holds distinct == messages == max + 1. log_time_inversions: in log-time order (file
// order among equal times, as wmr-replay publishes), how many messages have a lower seq than the
// one before them; a recording whose replay keeps each topic's order has 0. seq_per_robot: the
// same per "topic@robot_id" (robot_id decoded from the payload too): a fleet's robots one by one.

import { readFile } from "node:fs/promises";

import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

const MAGIC = Uint8Array.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]);
const FOOTER_BYTES = 1 + 8 + 8 + 8 + 4;

function endsWithMagic(bytes) {
  if (bytes.length < 2 * MAGIC.length + FOOTER_BYTES) return false;
  const tail = bytes.subarray(bytes.length - MAGIC.length);
  return MAGIC.every((b, i) => tail[i] === b);
}

function hex(n) {
  return "0x" + (n >>> 0).toString(16).padStart(8, "0");
}

// The seq of a wmr.idl sample: 4-byte encapsulation header, robot_id (uint16) at 0, seq (uint64)
// aligned to 8 in the CDR body. Byte order from the encapsulation kind (0x0001 CDR_LE).
function payloadSeq(data) {
  if (data.length < 4 + 16) return undefined;
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const littleEndian = (view.getUint16(0, false) & 0x0001) === 1;
  return view.getBigUint64(4 + 8, littleEndian);
}

// robot_id, the key of every wmr.idl sample: the first uint16 of the CDR body.
function payloadRobot(data) {
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const littleEndian = (view.getUint16(0, false) & 0x0001) === 1;
  return view.getUint16(4, littleEndian);
}

const WITH_SEQ = process.argv.includes("--seq");
const WITH_METADATA = process.argv.includes("--metadata");

// Topics whose type has no seq after robot_id (Health; the live parameter topics of issue 15).
const NO_SEQ_TOPICS = new Set(["wmr/health", "wmr/parameter_request", "wmr/parameter_answer"]);

class Tally {
  constructor(withSeq) {
    this.withSeq = withSeq;
    this.messages = 0;
    this.seqs = new Map();  // topic -> Map(seq -> count)
    this.spans = new Map();  // topic -> {first, last} log time
    this.order = new Map();  // topic -> [[logTime, seq], ...] in file order
    this.byRobot = undefined;  // --seq: the same per "topic@robot_id" (a fleet's robots)
    this.perTopic = new Map();
    this.first = undefined;
    this.last = undefined;
    this.metadataNames = [];
    this.metadata = [];
  }
  addMetadata(name, map) {
    this.metadataNames.push(name);
    this.metadata.push({ name, values: Object.fromEntries(map) });
  }
  message(topic, logTime, data) {
    this.messages += 1;
    if (!NO_SEQ_TOPICS.has(topic) && data !== undefined) {
      const seq = payloadSeq(data);
      if (seq !== undefined && this.withSeq) {
        if (this.byRobot === undefined) this.byRobot = new Tally(false);
        this.byRobot.message(topic + "@" + payloadRobot(data), logTime, data);
      }
      if (seq !== undefined) {
        if (!this.seqs.has(topic)) this.seqs.set(topic, new Map());
        const m = this.seqs.get(topic);
        m.set(seq, (m.get(seq) ?? 0) + 1);
        if (!this.order.has(topic)) this.order.set(topic, []);
        this.order.get(topic).push([logTime, seq]);
        const span = this.spans.get(topic) ?? { first: logTime, last: logTime };
        if (logTime < span.first) span.first = logTime;
        if (logTime > span.last) span.last = logTime;
        this.spans.set(topic, span);
      }
    }
    this.perTopic.set(topic, (this.perTopic.get(topic) ?? 0) + 1);
    if (this.first === undefined || logTime < this.first) this.first = logTime;
    if (this.last === undefined || logTime > this.last) this.last = logTime;
  }
  toJson(complete, schemas, channels) {
    const out = this.baseJson(complete, schemas, channels);
    if (this.withSeq) {
      out.seq_per_topic = this.seqJson();
      out.seq_per_robot = this.byRobot === undefined ? {} : this.byRobot.seqJson();
    }
    return out;
  }
  seqJson() {
    const seqPerTopic = {};
    for (const topic of [...this.seqs.keys()].sort()) {
      const m = this.seqs.get(topic);
      let min, max, messages = 0, duplicates = 0;
      for (const [seq, n] of m) {
        messages += n;
        duplicates += n - 1;
        if (min === undefined || seq < min) min = seq;
        if (max === undefined || seq > max) max = seq;
      }
      const span = this.spans.get(topic);
      // Array.prototype.sort is stable: equal log times keep file order.
      const byTime = [...this.order.get(topic)].sort((a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : 0));
      let inversions = 0;
      for (let i = 1; i < byTime.length; i++) if (byTime[i][1] < byTime[i - 1][1]) inversions += 1;
      seqPerTopic[topic] = {
        messages, distinct: m.size, min: Number(min), max: Number(max), duplicates,
        first_log_time: String(span.first), last_log_time: String(span.last),
        log_time_inversions: inversions,
      };
    }
    return seqPerTopic;
  }
  baseJson(complete, schemas, channels) {
    const perTopic = {};
    for (const topic of [...this.perTopic.keys()].sort()) perTopic[topic] = this.perTopic.get(topic);
    return {
      complete,
      schemas,
      channels,
      messages: this.messages,
      messages_per_topic: perTopic,
      first_log_time: String(this.first ?? 0n),
      last_log_time: String(this.last ?? 0n),
      metadata_names: this.metadataNames,
      ...(WITH_METADATA ? { metadata: this.metadata } : {}),
    };
  }
}

async function readIndexed(bytes, decompressHandlers) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

  // The indexed reader trusts the summary; check the two whole-file CRCs ourselves.
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const dataEnd = Number(reader.dataEndOffset);
  if (reader.dataSectionCrc !== undefined && reader.dataSectionCrc !== 0) {
    const computed = crc32(bytes.subarray(0, dataEnd));
    if (computed !== reader.dataSectionCrc) {
      throw new Error(`data section CRC ${hex(computed)} != stored ${hex(reader.dataSectionCrc)}`);
    }
  }
  const footerStart = bytes.length - MAGIC.length - FOOTER_BYTES;
  const summaryStart = Number(reader.footer.summaryStart);
  if (reader.footer.summaryCrc !== 0 && summaryStart !== 0) {
    const computed = crc32(bytes.subarray(summaryStart, footerStart + 1 + 8 + 8 + 8));
    if (computed !== reader.footer.summaryCrc) {
      throw new Error(`summary CRC ${hex(computed)} != stored ${hex(reader.footer.summaryCrc)}`);
    }
  }
  if (view.getUint8(footerStart) !== 0x02) throw new Error("no Footer record before the magic");

  const tally = new Tally(WITH_SEQ);
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    if (channel === undefined) throw new Error(`message on unknown channel ${message.channelId}`);
    tally.message(channel.topic, message.logTime, message.data);
  }
  for await (const metadata of reader.readMetadata()) {
    tally.addMetadata(metadata.name, metadata.metadata);
  }
  if (reader.statistics !== undefined && Number(reader.statistics.messageCount) !== tally.messages) {
    throw new Error(
      `Statistics count ${reader.statistics.messageCount} messages, indexes give ${tally.messages}`,
    );
  }
  return tally.toJson(true, reader.schemasById.size, reader.channelsById.size);
}

function readStream(bytes, decompressHandlers) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const schemas = new Set();
  const channels = new Map();
  const tally = new Tally(WITH_SEQ);
  for (let record; (record = reader.nextRecord()); ) {
    switch (record.type) {
      case "Schema":
        schemas.add(record.id);
        break;
      case "Channel":
        channels.set(record.id, record);
        break;
      case "Message": {
        const channel = channels.get(record.channelId);
        if (channel === undefined) throw new Error(`message on unknown channel ${record.channelId}`);
        tally.message(channel.topic, record.logTime, record.data);
        break;
      }
      case "Metadata":
        tally.addMetadata(record.name, record.metadata);
        break;
      default:
        break;
    }
  }
  return tally.toJson(reader.done(), schemas.size, channels.size);
}

async function main() {
  const file = process.argv.slice(2).filter((a) => a !== "--seq" && a !== "--metadata")[0];
  if (file === undefined) {
    process.stderr.write("usage: node verify.mjs [--seq] [--metadata] FILE.mcap\n");
    process.exit(2);
  }
  const bytes = new Uint8Array(await readFile(file));
  const decompressHandlers = await loadDecompressHandlers();
  const result = endsWithMagic(bytes)
    ? await readIndexed(bytes, decompressHandlers)
    : readStream(bytes, decompressHandlers);
  process.stdout.write(JSON.stringify(result) + "\n");
}

main().catch((error) => {
  process.stderr.write(`verify.mjs: ${error?.stack ?? error}\n`);
  process.exit(1);
});
