#!/usr/bin/env node
// SPDX-License-Identifier: BSD-3-Clause
// Independent ULog check: parses a log with @foxglove/ulog (the reader Foxglove Studio uses)
// and prints a JSON summary: info, parameters, subscriptions with field names, sample counts
// and the first and last sample of every subscription; with --samples a,b every sample of the
// topics named. Used by the logger compatibility tests.
//   node dump_ulog.js [--samples TOPIC[,TOPIC...]] FILE.ulg
"use strict";
const path = require("path");
const modules = process.env.APFLIGHT_ULOG_READER_DIR
  ? path.join(process.env.APFLIGHT_ULOG_READER_DIR, "node_modules")
  : path.join(__dirname, "..", "..", "build", "deps", "ulog_reader", "node_modules");
const { ULog } = require(path.join(modules, "@foxglove", "ulog"));
const { FileReader } = require(path.join(modules, "@foxglove", "ulog", "node"));

function plain(v) {
  if (typeof v === "bigint") return Number(v);
  if (v instanceof Uint8Array) return Array.from(v);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

async function main() {
  const args = process.argv.slice(2);
  let sampled = new Set();
  const i = args.indexOf("--samples");
  if (i >= 0) {
    if (i + 1 >= args.length) throw new Error("--samples needs a comma-separated topic list");
    sampled = new Set(args[i + 1].split(","));
    args.splice(i, 2);
  }
  if (args.length !== 1) throw new Error("usage: dump_ulog.js [--samples TOPIC[,TOPIC...]] FILE.ulg");
  const file = args[0];
  const ulog = new ULog(new FileReader(file));
  await ulog.open();
  const out = { info: {}, parameters: {}, subscriptions: {}, logs: [] };
  for (const [k, v] of ulog.header.information) out.info[k] = plain(v);
  for (const [k, v] of ulog.header.parameters) out.parameters[k] = v.value;
  for (const [id, sub] of ulog.subscriptions) {
    out.subscriptions[id] = {
      name: sub.name,
      multi_id: sub.multiId,
      fields: sub.fields.map((f) => f.name),
      count: 0,
      first: null,
      last: null,
    };
    if (sampled.has(sub.name)) out.subscriptions[id].samples = [];
  }
  for await (const msg of ulog.readMessages()) {
    if (msg.type === 68 /* 'D' */) {
      const s = out.subscriptions[msg.msgId];
      s.count += 1;
      if (s.first === null) s.first = plain(msg.value);
      s.last = plain(msg.value);
      if (s.samples) s.samples.push(s.last);
    } else if (msg.type === 76 /* 'L' */) {
      out.logs.push({ level: msg.logLevel, message: msg.message });
    }
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stderr.write(`dump_ulog: ${e && e.stack ? e.stack : e}\n`);
  process.exit(1);
});
