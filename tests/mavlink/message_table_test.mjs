// SPDX-License-Identifier: BSD-3-Clause
// The MAVLink message table (src/lib/mavlink/messages.yaml) against an independent
// implementation, node-mavlink: every message's id, CRC_EXTRA and wire field order (base fields
// sorted by type size, stable, then the extensions in definition order) must match the
// definitions node-mavlink was generated from. The table may leave off trailing extensions (a
// MAVLink 2 receiver reads them as zero), never base fields.
//   node message_table_test.mjs MESSAGES_YAML
import fs from 'node:fs';
import { REGISTRY } from '../../tools/mavlink_client/gcs.mjs';

const TYPE_BYTES = {
  uint8_t: 1, int8_t: 1, char: 1, uint16_t: 2, int16_t: 2, uint32_t: 4, int32_t: 4,
  float: 4, uint64_t: 8, int64_t: 8, double: 8,
};

// The table's own subset of YAML: NAME: / id: / crc_extra: / fields: / extensions: / - [..].
function readTable(text) {
  const messages = [];
  let current = null;
  let section = null;
  for (const raw of text.split('\n')) {
    const line = raw.replace(/#.*$/, '').trimEnd();
    if (!line.trim()) continue;
    let m;
    if ((m = /^([A-Z0-9_]+):$/.exec(line))) {
      current = { name: m[1], fields: [], extensions: [] };
      messages.push(current);
    } else if ((m = /^\s+id:\s*(\d+)$/.exec(line))) {
      current.id = Number(m[1]);
    } else if ((m = /^\s+crc_extra:\s*(\d+)$/.exec(line))) {
      current.crcExtra = Number(m[1]);
    } else if ((m = /^\s+(fields|extensions):$/.exec(line))) {
      section = m[1];
    } else if ((m = /^\s+-\s*\[(\w+),\s*(\w+)(?:,\s*(\d+))?\]$/.exec(line))) {
      current[section].push({ name: m[1], type: m[2] });
    } else {
      throw new Error(`unreadable line in the table: '${raw}'`);
    }
  }
  return messages;
}

function wireOrder(message) {
  const base = message.fields.map((f, i) => ({ ...f, i }));
  base.sort((a, b) => TYPE_BYTES[b.type] - TYPE_BYTES[a.type] || a.i - b.i);
  return [...base, ...message.extensions].map((f) => f.name);
}

const table = readTable(fs.readFileSync(process.argv[2], 'utf8'));
const failures = [];
for (const message of table) {
  const clazz = REGISTRY[message.id];
  const problems = [];
  if (!clazz) {
    problems.push(`id ${message.id} unknown to node-mavlink`);
  } else {
    if (clazz.MSG_NAME !== message.name) problems.push(`id ${message.id} is ${clazz.MSG_NAME}`);
    if (clazz.MAGIC_NUMBER !== message.crcExtra)
      problems.push(`CRC_EXTRA ${message.crcExtra}, node-mavlink ${clazz.MAGIC_NUMBER}`);
    const ours = wireOrder(message);
    const theirs = clazz.FIELDS.map((f) => f.source);
    const baseCount = clazz.FIELDS.filter((f) => !f.extension).length;
    const prefix = ours.every((name, i) => name === theirs[i]);
    if (!prefix || ours.length < baseCount)
      problems.push(`wire order ${ours.join(',')}, node-mavlink ${theirs.join(',')}`);
  }
  console.log(`${problems.length ? 'FAIL' : 'ok  '} ${message.name} (${message.id})${problems.length ? ': ' + problems.join('; ') : ''}`);
  if (problems.length) failures.push(message.name);
}
if (table.length < 3) failures.push('the table has fewer than 3 messages');
console.log(failures.length ? `${failures.length} FAILED` : `all ${table.length} messages match`);
process.exit(failures.length ? 1 : 0);
