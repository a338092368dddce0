#!/usr/bin/env node
// node verify_many.mjs EXPECTED.json
//
// Reads many MCAP files with @mcap/core in one process (one node start for hundreds of files) and
// checks each against what EXPECTED.json says it must hold: a list of
//   {file, messages, messages_per_topic, first_log_time, last_log_time, payload_crc,
//    metadata_names}
// with `file` relative to EXPECTED.json's folder. Each file must be complete: it is read with
// McapIndexedReader (through its summary: chunk indexes, statistics), every chunk CRC validated,
// the data-section and summary CRCs recomputed here, and its Statistics message count must equal
// the messages read. payload_crc is the CRC-32 of the message payloads concatenated in log-time
// order (file order among equal times). Prints one line per failing file and a total; exit 0 when
// every file is as expected, 1 otherwise.

import { readFile } from "node:fs/promises";
import path from "node:path";

import { crc32, crc32Final, crc32Init, crc32Update } from "@foxglove/crc";
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

const FOOTER_BYTES = 1 + 8 + 8 + 8 + 4;

async function readOne(file, decompressHandlers) {
  const bytes = new Uint8Array(await readFile(file));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const dataEnd = Number(reader.dataEndOffset);
  if (reader.dataSectionCrc !== undefined && reader.dataSectionCrc !== 0) {
    if (crc32(bytes.subarray(0, dataEnd)) !== reader.dataSectionCrc) {
      throw new Error("data section CRC mismatch");
    }
  }
  const footerStart = bytes.length - 8 - FOOTER_BYTES;
  const summaryStart = Number(reader.footer.summaryStart);
  if (reader.footer.summaryCrc !== 0 && summaryStart !== 0) {
    if (crc32(bytes.subarray(summaryStart, footerStart + 1 + 8 + 8 + 8)) !== reader.footer.summaryCrc) {
      throw new Error("summary CRC mismatch");
    }
  }
  let messages = 0;
  const perTopic = {};
  let first, last;
  let crc = crc32Init();
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(m.channelId);
    if (channel === undefined) throw new Error(`message on unknown channel ${m.channelId}`);
    messages += 1;
    perTopic[channel.topic] = (perTopic[channel.topic] ?? 0) + 1;
    if (first === undefined || m.logTime < first) first = m.logTime;
    if (last === undefined || m.logTime > last) last = m.logTime;
    crc = crc32Update(crc, m.data);
  }
  const metadataNames = [];
  for await (const md of reader.readMetadata()) metadataNames.push(md.name);
  if (reader.statistics === undefined) throw new Error("no Statistics record");
  if (Number(reader.statistics.messageCount) !== messages) {
    throw new Error(`Statistics count ${reader.statistics.messageCount}, indexes give ${messages}`);
  }
  return {
    messages,
    messages_per_topic: perTopic,
    first_log_time: String(first ?? 0n),
    last_log_time: String(last ?? 0n),
    payload_crc: messages === 0 ? 0 : crc32Final(crc),
    metadata_names: metadataNames,
  };
}

function sameJson(a, b) {
  const norm = (v) =>
    v && typeof v === "object" && !Array.isArray(v)
      ? Object.fromEntries(Object.keys(v).sort().map((k) => [k, norm(v[k])]))
      : Array.isArray(v) ? v.map(norm) : v;
  return JSON.stringify(norm(a)) === JSON.stringify(norm(b));
}

async function main() {
  const expectedFile = process.argv[2];
  if (expectedFile === undefined) {
    process.stderr.write("usage: node verify_many.mjs EXPECTED.json\n");
    process.exit(2);
  }
  const dir = path.dirname(expectedFile);
  const expected = JSON.parse(await readFile(expectedFile, "utf8"));
  const decompressHandlers = await loadDecompressHandlers();
  let failures = 0;
  for (const entry of expected) {
    const { file, ...want } = entry;
    let got;
    try {
      got = await readOne(path.join(dir, file), decompressHandlers);
    } catch (error) {
      failures += 1;
      process.stdout.write(`FAIL ${file}: @mcap/core: ${error?.message ?? error}\n`);
      continue;
    }
    if (!sameJson(got, want)) {
      failures += 1;
      process.stdout.write(`FAIL ${file}:\n  expected ${JSON.stringify(want)}\n  read     ${JSON.stringify(got)}\n`);
    }
  }
  process.stdout.write(`verify_many: ${expected.length - failures} of ${expected.length} files as expected\n`);
  process.exit(failures === 0 && expected.length > 0 ? 0 : 1);
}

main().catch((error) => {
  process.stderr.write(`verify_many.mjs: ${error?.stack ?? error}\n`);
  process.exit(1);
});
