#!/usr/bin/env node
// SPDX-License-Identifier: BSD-3-Clause
// Measures the MAVLink link of a SITL vehicle with node-mavlink over loopback UDP and prints the
// figures of its targets:
//   link  (apflight-sitl --offboard): each telemetry message's rate against its MAV_RATE_*
//         parameter, COMMAND_ACK latency (arm/disarm through the commander), full parameter list
//         transfer time;
//   flood (apflight-sitl --realtime, a scripted circle flight with MAV_EN=1): 10 000 frames/s
//         at the vehicle for 30 s, then the work queues' deadline misses from its metrics.json
//         (SECONDS 0: the same flight without a flood, the baseline);
//   mission (apflight-sitl --offboard): a 10-item mission (take-off and 9 waypoints, about 740 m at
//         12 m/s) uploaded 5 times: MISSION_COUNT to the last item sent (the transfer) and to
//         the final MISSION_ACK (transfer and the onboard plan).
//   node tools/mavlink_client/mavlink_bench.mjs link|flood|mission APFLIGHT_SITL OUT_DIR [SECONDS]
import fs from 'node:fs';
import path from 'node:path';
import { common, Gcs, missionItem, percentile, uploadMission } from './gcs.mjs';
import { startVehicle } from '../../tests/mavlink/vehicle_process.mjs';

const [mode, sitl, out, secondsArg] = process.argv.slice(2);
const seconds = secondsArg !== undefined ? Number(secondsArg) : mode === 'flood' ? 30 : 20;
const sleep = (ms) => new Promise((res) => setTimeout(res, ms));
// The configured rates (module.yaml defaults of MAV_RATE_*; HEARTBEAT is fixed at 1 Hz).
const RATES = { HEARTBEAT: 1, SYS_STATUS: 2, EXTENDED_SYS_STATE: 2, BATTERY_STATUS: 2, ATTITUDE: 20, ATTITUDE_QUATERNION: 20,
  LOCAL_POSITION_NED: 10, GLOBAL_POSITION_INT: 10, GPS_RAW_INT: 5, VFR_HUD: 10 };

// Rate of the arrivals in [t0, t1]: intervals over the time they span (no count quantization).
function rateHz(times, t0, t1) {
  const w = times.filter((t) => t >= t0 && t <= t1);
  return w.length < 2 ? 0 : ((w.length - 1) * 1000) / (w[w.length - 1] - w[0]);
}

async function paramListMs(gcs) {
  const list = new common.ParamRequestList();
  list.targetSystem = 1;
  list.targetComponent = 1;
  const seen = new Set();
  const t0 = performance.now();
  const done = gcs.waitFor((n, d) => n === 'PARAM_VALUE' && seen.add(d.paramIndex) && seen.size === d.paramCount, 10000, 'list');
  await gcs.send(list);
  const { t } = await done;
  return { ms: t - t0, count: seen.size };
}

async function link() {
  const v = await startVehicle(sitl, out, { args: ['--max-time', String(seconds + 120)] });
  const gcs = new Gcs({ vehicle: { address: '127.0.0.1', port: v.port } });
  await gcs.ready;
  const beat = setInterval(() => gcs.heartbeat(), 1000);
  await gcs.heartbeat();
  await sleep(2000);
  const t0 = performance.now();
  await sleep(seconds * 1000);
  const t1 = performance.now();
  const rows = Object.entries(RATES).map(([name, hz]) => {
    const got = rateHz(gcs.arrivals.get(name) || [], t0, t1);
    return { name, configured_hz: hz, measured_hz: got, error_pct: (100 * (got - hz)) / hz };
  });
  const acks = [];
  const results = new Map();
  for (let i = 0; i < 200; i += 1) {
    const { ack, ms } = await gcs.command(400, [i % 2 === 0 ? 1 : 0]);
    acks.push(ms);
    results.set(ack.result, (results.get(ack.result) || 0) + 1);
    await sleep(100);  // 10 commands/s, inside MAV_CMD_RATE
  }
  const lists = [];
  for (let i = 0; i < 5; i += 1) lists.push(await paramListMs(gcs));
  clearInterval(beat);
  v.proc.kill('SIGTERM');
  gcs.close();
  v.defaultGcs.close();
  return { seconds, rates: rows, ack_ms: { n: acks.length, p50: percentile(acks, 0.5), p99: percentile(acks, 0.99), max: Math.max(...acks), results: Object.fromEntries(results) },
    param_list: { parameters: lists[0].count, ms: lists.map((l) => l.ms) }, invalid_frames: gcs.invalidFrames };
}

async function flood() {
  const v = await startVehicle(sitl, out, { args: ['--realtime', '--scenario', 'circle', '--speed', '12'], params: ['MAV_EN=1'], scripted: true });
  const gcs = new Gcs({ vehicle: { address: '127.0.0.1', port: v.port }, sysid: 2 });
  await gcs.ready;
  // A well-formed frame the vehicle decodes and ignores, and one with a bad checksum.
  const good = gcs.protocol.serialize(new common.Attitude(), 0);
  const bad = Buffer.from(good);
  bad[bad.length - 1] ^= 0xff;
  let sent = 0;
  const t0 = performance.now();
  while (performance.now() - t0 < seconds * 1000 && v.proc.exitCode === null) {
    const due = Math.floor(((performance.now() - t0) / 1000) * 10000);
    const batch = [];
    for (; sent < due; sent += 1) batch.push(gcs.sendRaw(sent % 2 ? good : bad));
    await Promise.all(batch);
    await sleep(1);
  }
  const floodS = (performance.now() - t0) / 1000;
  const code = await v.exited;
  gcs.close();
  v.defaultGcs.close();
  const metrics = JSON.parse(fs.readFileSync(path.join(out, 'metrics.json'), 'utf8'));
  return { frames_sent: sent, flood_s: floodS, frames_per_s: sent / floodS, exit_status: code, deadline_misses: metrics.deadline_misses,
    realtime_factor: metrics.realtime_factor };
}

async function mission() {
  const v = await startVehicle(sitl, out, { args: ['--max-time', '120'] });
  const gcs = new Gcs({ vehicle: { address: '127.0.0.1', port: v.port } });
  await gcs.ready;
  const beat = setInterval(() => gcs.heartbeat(), 1000);
  await gcs.heartbeat();
  const g = (await gcs.waitFor((n) => n === 'GLOBAL_POSITION_INT', 5000, 'GLOBAL_POSITION_INT')).data;
  const home = { latDeg: g.lat * 1e-7, lonDeg: g.lon * 1e-7 };
  // Gentle turns (about 28 deg) and 5 m climbs over 80 m legs: a route the planner accepts.
  const items = [missionItem(22, home, { heightM: 10 })];
  for (let i = 1; i <= 9; i += 1) {
    items.push(missionItem(16, home, { northM: 80 * i, eastM: (i % 2) * 20, heightM: 10 + 5 * (i % 3), params: [0, 3] }));
  }
  const runs = [];
  for (let i = 0; i < 5; i += 1) {
    const r = await uploadMission(gcs, items);
    runs.push({ result: r.ack.type, ms: r.ms, transfer_ms: r.transferMs, requests: r.requests });
  }
  clearInterval(beat);
  v.proc.kill('SIGTERM');
  gcs.close();
  v.defaultGcs.close();
  return { items: items.length, runs, invalid_frames: gcs.invalidFrames };
}

function printMission(r) {
  console.log(`mission upload, ${r.items} items, 5 uploads (MISSION_ACK result, transfer ms, total ms):`);
  for (const x of r.runs) console.log(`  result ${x.result}, transfer ${x.transfer_ms.toFixed(1)} ms, to MISSION_ACK ${x.ms.toFixed(1)} ms`);
  const total = r.runs.map((x) => x.ms);
  const transfer = r.runs.map((x) => x.transfer_ms);
  console.log(`median: transfer ${percentile(transfer, 0.5).toFixed(1)} ms, to MISSION_ACK ${percentile(total, 0.5).toFixed(1)} ms`);
}

function printLink(r) {
  console.log(`| message | configured Hz | measured Hz | error % |\n|---|---|---|---|`);
  for (const x of r.rates) console.log(`| ${x.name} | ${x.configured_hz} | ${x.measured_hz.toFixed(3)} | ${x.error_pct.toFixed(2)} |`);
  console.log(`\nCOMMAND_ACK (arm/disarm, ${r.ack_ms.n} commands): p50 ${r.ack_ms.p50.toFixed(2)} ms, p99 ${r.ack_ms.p99.toFixed(2)} ms, max ${r.ack_ms.max.toFixed(2)} ms; results ${JSON.stringify(r.ack_ms.results)}`);
  console.log(`parameter list (${r.param_list.parameters} parameters), 5 transfers: ${r.param_list.ms.map((m) => m.toFixed(1)).join(', ')} ms`);
  console.log(`frames node-mavlink rejected: ${r.invalid_frames}`);
}

async function main() {
  if (!['link', 'flood', 'mission'].includes(mode) || !sitl || !out) {
    console.error('usage: mavlink_bench.mjs link|flood|mission APFLIGHT_SITL OUT_DIR [SECONDS]');
    process.exit(2);
  }
  fs.mkdirSync(out, { recursive: true });
  const r = mode === 'link' ? await link() : mode === 'mission' ? await mission() : await flood();
  fs.writeFileSync(path.join(out, `mavlink_${mode}.json`), `${JSON.stringify(r, null, 2)}\n`);
  if (mode === 'link') printLink(r);
  else if (mode === 'mission') printMission(r);
  else console.log(`flood: ${r.frames_sent} frames in ${r.flood_s.toFixed(1)} s (${r.frames_per_s.toFixed(0)}/s); exit ${r.exit_status}; deadline misses ${JSON.stringify(r.deadline_misses)}`);
  process.exit(0);
}

main().catch((e) => { console.error(`mavlink_bench: ${e.message}`); process.exit(1); });
