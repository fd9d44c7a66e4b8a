// SPDX-License-Identifier: BSD-3-Clause
// A minimal ground station on node-mavlink, the independent MAVLink implementation the tests and
// measurements use: UDP on loopback, every datagram through node-mavlink's splitter (which
// checks each frame's checksum with the message's CRC_EXTRA) and parser, decoded with the
// common message set.
import dgram from 'node:dgram';
import { createRequire } from 'node:module';
import path from 'node:path';
import { PassThrough } from 'node:stream';
import { fileURLToPath } from 'node:url';

// node-mavlink as tools/setup.sh installs it (build/deps/mavlink_client), or from
// APFLIGHT_MAVLINK_CLIENT_DIR.
const here = path.dirname(fileURLToPath(import.meta.url));
const installDir = process.env.APFLIGHT_MAVLINK_CLIENT_DIR || path.join(here, '..', '..', 'build', 'deps', 'mavlink_client');
const require = createRequire(path.join(installDir, 'node_modules', 'index.js'));
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common,
} = require('node-mavlink');
export { minimal, common };

export const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
export const MAV_TYPE_GCS = 6;
export const PARAM_TYPE_INT32 = 6;
export const PARAM_TYPE_REAL32 = 9;

export class Gcs {
  // port 0: an ephemeral port. vehicle: { address, port }.
  constructor({ port = 0, vehicle = null, sysid = 255, compid = 190 } = {}) {
    this.vehicle = vehicle;
    this.protocol = new MavLinkProtocolV2(sysid, compid);
    this.seq = 0;
    this.counts = new Map();       // message name -> count
    this.arrivals = new Map();     // message name -> [ms, ...]
    this.listeners = new Set();
    this.undecoded = 0;
    this.texts = new Map();        // STATUSTEXT id -> text so far
    this.input = new PassThrough();
    this.splitter = new MavLinkPacketSplitter();
    this.input.pipe(this.splitter).pipe(new MavLinkPacketParser()).on('data', (p) => this.onPacket(p));
    this.socket = dgram.createSocket('udp4');
    this.socket.on('message', (buf) => this.input.write(buf));
    this.ready = new Promise((resolve, reject) => {
      this.socket.once('error', reject);
      this.socket.bind(port, '127.0.0.1', () => resolve(this.socket.address().port));
    });
  }

  // Frames the splitter rejected (bad checksum or CRC_EXTRA, unknown to node-mavlink).
  get invalidFrames() { return this.splitter.invalidPackages + this.splitter.unknownPackagesCount; }
  get validFrames() { return this.splitter.validPackages; }

  onPacket(packet) {
    const clazz = REGISTRY[packet.header.msgid];
    if (!clazz) { this.undecoded += 1; return; }
    let data = packet.protocol.data(packet.payload, clazz);
    const name = clazz.MSG_NAME;
    if (name === 'STATUSTEXT' && data.id) data = this.joinChunks(data);
    const t = performance.now();
    this.counts.set(name, (this.counts.get(name) || 0) + 1);
    if (!this.arrivals.has(name)) this.arrivals.set(name, []);
    this.arrivals.get(name).push(t);
    for (const l of [...this.listeners]) l(name, data, packet, t);
  }

  // A long STATUSTEXT comes in 50-character chunks sharing an id: the last chunk (shorter than
  // 50) is delivered with the whole text.
  joinChunks(data) {
    const text = (this.texts.get(data.id) || '') + data.text;
    if (data.text.length >= 50) { this.texts.set(data.id, text); return data; }
    this.texts.delete(data.id);
    return { ...data, text };
  }

  sendRaw(buf) {
    return new Promise((resolve, reject) => this.socket.send(buf, this.vehicle.port, this.vehicle.address,
      (e) => (e ? reject(e) : resolve())));
  }

  send(message) {
    const buf = this.protocol.serialize(message, this.seq);
    this.seq = (this.seq + 1) & 255;
    return this.sendRaw(buf);
  }

  // Resolves with the first (name, data) for which pred is true, rejects after timeoutMs.
  waitFor(pred, timeoutMs, what = 'message') {
    return new Promise((resolve, reject) => {
      const l = (name, data, packet, t) => {
        if (pred(name, data, packet)) { clearTimeout(timer); this.listeners.delete(l); resolve({ name, data, packet, t }); }
      };
      const timer = setTimeout(() => { this.listeners.delete(l); reject(new Error(`timeout waiting for ${what}`)); }, timeoutMs);
      this.listeners.add(l);
    });
  }

  heartbeat() {
    const hb = new minimal.Heartbeat();
    hb.type = MAV_TYPE_GCS;
    hb.autopilot = 8; // MAV_AUTOPILOT_INVALID
    hb.mavlinkVersion = 3;
    return this.send(hb);
  }

  // COMMAND_LONG; resolves with { ack, ms } (the COMMAND_ACK and its latency).
  async command(cmd, params = [], { target = 1, timeoutMs = 2000 } = {}) {
    const c = new common.CommandLong();
    c.targetSystem = target;
    c.targetComponent = 1;
    c.command = cmd;
    const p = [...params, 0, 0, 0, 0, 0, 0, 0];
    [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = p;
    const t0 = performance.now();
    const got = this.waitFor((n, d) => n === 'COMMAND_ACK' && d.command === cmd, timeoutMs, `COMMAND_ACK ${cmd}`);
    await this.send(c);
    const { data, t } = await got;
    return { ack: data, ms: t - t0 };
  }

  close() { this.socket.close(); }
}

// The value of a PARAM_VALUE: integers travel bytewise in the float field.
export function paramNumber(pv) {
  if (pv.paramType !== PARAM_TYPE_INT32) return pv.paramValue;
  const b = Buffer.alloc(4);
  b.writeFloatLE(pv.paramValue);
  return b.readInt32LE(0);
}

export function paramSetMessage(name, value, type, target = 1) {
  const m = new common.ParamSet();
  m.targetSystem = target;
  m.targetComponent = 1;
  m.paramId = name;
  m.paramType = type;
  if (type === PARAM_TYPE_INT32) {
    const b = Buffer.alloc(4);
    b.writeInt32LE(value);
    m.paramValue = b.readFloatLE(0);
  } else {
    m.paramValue = value;
  }
  return m;
}

export function percentile(values, q) {
  const s = [...values].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil(q * s.length) - 1)];
}

// ---- the mission protocol, ground-station side (https://mavlink.io/en/services/mission.html)
export const MAV_FRAME_MISSION = 2;
export const MAV_FRAME_GLOBAL_RELATIVE_ALT_INT = 6;

// A MISSION_ITEM_INT at north/east metres from home (lat/lon degrees), height above home.
export function missionItem(command, home, { northM = 0, eastM = 0, heightM = 0, params = [] } = {}) {
  const m = new common.MissionItemInt();
  m.targetSystem = 1;
  m.targetComponent = 1;
  m.command = command;
  m.autocontinue = 1;
  const R = 6371000;
  const position = northM !== 0 || eastM !== 0 || command === 22 || command === 16 || command === 19;
  m.frame = position ? MAV_FRAME_GLOBAL_RELATIVE_ALT_INT : MAV_FRAME_MISSION;
  if (northM !== 0 || eastM !== 0) {
    m.x = Math.round((home.latDeg + (northM / R) * (180 / Math.PI)) * 1e7);
    m.y = Math.round((home.lonDeg + (eastM / (R * Math.cos((home.latDeg * Math.PI) / 180))) * (180 / Math.PI)) * 1e7);
  }
  m.z = heightM;
  [m.param1, m.param2, m.param3, m.param4] = [...params, 0, 0, 0, 0];
  return m;
}

// Uploads the items (as QGroundControl does: MISSION_COUNT, then each MISSION_ITEM_INT the
// vehicle asks for); resolves with { ack (the final MISSION_ACK), ms (MISSION_COUNT to the final
// MISSION_ACK), transferMs (to the last item sent), requests }.
export async function uploadMission(gcs, items, { timeoutMs = 15000 } = {}) {
  const t0 = performance.now();
  let requests = 0;
  let lastItemMs = 0;
  const onRequest = (n, d) => {
    if (n !== 'MISSION_REQUEST_INT' || d.seq >= items.length) return;
    requests += 1;
    const item = items[d.seq];
    item.seq = d.seq;
    gcs.send(item).then(() => { if (d.seq === items.length - 1) lastItemMs = performance.now() - t0; });
  };
  gcs.listeners.add(onRequest);
  const acked = gcs.waitFor((n) => n === 'MISSION_ACK', timeoutMs, 'MISSION_ACK');
  const count = new common.MissionCount();
  count.targetSystem = 1;
  count.targetComponent = 1;
  count.count = items.length;
  await gcs.send(count);
  try {
    const { data, t } = await acked;
    return { ack: data, ms: t - t0, transferMs: lastItemMs, requests };
  } finally {
    gcs.listeners.delete(onRequest);
  }
}

// Downloads the vehicle's mission: resolves with its MISSION_ITEM_INTs in order.
export async function downloadMission(gcs, { timeoutMs = 5000 } = {}) {
  const list = new common.MissionRequestList();
  list.targetSystem = 1;
  list.targetComponent = 1;
  const counted = gcs.waitFor((n) => n === 'MISSION_COUNT', timeoutMs, 'MISSION_COUNT');
  await gcs.send(list);
  const { count } = (await counted).data;
  const items = [];
  for (let seq = 0; seq < count; seq += 1) {
    const r = new common.MissionRequestInt();
    r.targetSystem = 1;
    r.targetComponent = 1;
    r.seq = seq;
    const got = gcs.waitFor((n, d) => n === 'MISSION_ITEM_INT' && d.seq === seq, timeoutMs, `MISSION_ITEM_INT ${seq}`);
    await gcs.send(r);
    items.push((await got).data);
  }
  const ack = new common.MissionAck();
  ack.targetSystem = 1;
  ack.targetComponent = 1;
  ack.type = 0;
  await gcs.send(ack);
  return items;
}
