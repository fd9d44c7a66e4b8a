// SPDX-License-Identifier: BSD-3-Clause
// MAVLink with an independent implementation (node-mavlink): a SITL vehicle over loopback UDP
// is listed, read and set (parameters), armed, taken off, landed and disarmed; every frame it
// sends must pass node-mavlink's checksum with CRC_EXTRA; malformed input is ignored and
// counted (SYS_STATUS.errors_comm), a flood leaves the vehicle flying.
// apflight-gcs disarm (DDS) acts on the same vehicle and its refusal shows on MAVLink; a mission
// uploaded over DDS and started over MAVLink falls back to hold when the MAVLink ground station's
// heartbeats stop (the offboard link-loss failsafe).
//   node mavlink_flight_test.mjs APFLIGHT_SITL APFLIGHT_GCS APFLIGHT_PLAN DDS_CONFIG OUT_DIR
import { spawnSync } from 'node:child_process';
import { common, Gcs, paramNumber, paramSetMessage, PARAM_TYPE_INT32, PARAM_TYPE_REAL32 } from '../../tools/mavlink_client/gcs.mjs';
import { startVehicle } from './vehicle_process.mjs';

const [sitl, gcsBin, planBin, ddsConfig, out] = process.argv.slice(2);
let ddsDomain = 0;
// apflight-gcs over DDS; its exit status.
function ddsGcs(...args) {
  return run(gcsBin, ['--domain', String(ddsDomain), '--dds-config', ddsConfig, '--timeout', '20', ...args]);
}
function run(bin, args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', timeout: 60000 });
  process.stdout.write(r.stdout || '');
  process.stderr.write(r.stderr || '');
  return r.status;
}
const failures = [];
function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures.push(what);
}
const TELEMETRY = ['HEARTBEAT', 'SYS_STATUS', 'GPS_RAW_INT', 'ATTITUDE', 'ATTITUDE_QUATERNION',
  'LOCAL_POSITION_NED', 'GLOBAL_POSITION_INT', 'VFR_HUD', 'EXTENDED_SYS_STATE', 'BATTERY_STATUS'];
const MAV = { ARM: 400, TAKEOFF: 22, LAND: 21, MISSION_START: 300 };

const nextOf = (gcs, name, pred = () => true, ms = 5000) => gcs.waitFor((n, d) => n === name && pred(d), ms, name).then((r) => r.data);
const statusText = (gcs, re, ms = 3000) => gcs.waitFor((n, d) => n === 'STATUSTEXT' && re.test(d.text), ms, `STATUSTEXT ${re}`);

async function paramChecks(gcs) {
  const list = new common.ParamRequestList();
  list.targetSystem = 1;
  list.targetComponent = 1;
  const seen = new Map();
  let count = -1;
  const done = gcs.waitFor((n, d) => {
    if (n !== 'PARAM_VALUE') return false;
    seen.set(d.paramIndex, d);
    count = d.paramCount;
    return seen.size === count;
  }, 10000, 'the whole parameter list');
  await gcs.send(list);
  await done.catch(() => {});
  check(count > 100 && seen.size === count, `PARAM_REQUEST_LIST: ${seen.size} of ${count} parameters`);
  const read = new common.ParamRequestRead();
  read.targetSystem = 1; read.targetComponent = 1; read.paramId = 'MAV_GCS_PORT'; read.paramIndex = -1;
  const port = nextOf(gcs, 'PARAM_VALUE', (d) => d.paramId === 'MAV_GCS_PORT');
  await gcs.send(read);
  const pv = await port;
  check(pv.paramType === PARAM_TYPE_INT32 && paramNumber(pv) > 0, `PARAM_REQUEST_READ MAV_GCS_PORT: int32 ${paramNumber(pv)}`);
  const dist = nextOf(gcs, 'PARAM_VALUE', (d) => d.paramId === 'COM_MIS_DIST');
  await gcs.send(paramSetMessage('COM_MIS_DIST', 3.0, PARAM_TYPE_REAL32));
  check((await dist).paramValue === 3, 'PARAM_SET COM_MIS_DIST=3 on the ground: echoed');
  const echo = nextOf(gcs, 'PARAM_VALUE', (d) => d.paramId === 'COM_TKO_HEIGHT');
  await gcs.send(paramSetMessage('COM_TKO_HEIGHT', 3.0, PARAM_TYPE_REAL32));
  check((await echo).paramValue === 3, 'PARAM_SET COM_TKO_HEIGHT=3 on the ground: echoed');
  const refused = statusText(gcs, /COM_TKO_HEIGHT: out of range \(1000, allowed 0.5 .. 100 m\)/);
  const kept = nextOf(gcs, 'PARAM_VALUE', (d) => d.paramId === 'COM_TKO_HEIGHT');
  await gcs.send(paramSetMessage('COM_TKO_HEIGHT', 1000, PARAM_TYPE_REAL32));
  check((await kept).paramValue === 3 && !!(await refused), 'PARAM_SET out of range: refused with the range, value kept');
  const wrongType = statusText(gcs, /MAV_GCS_PORT: wrong type/);
  await gcs.send(paramSetMessage('MAV_GCS_PORT', 1.5, PARAM_TYPE_REAL32));
  check(!!(await wrongType), 'PARAM_SET of an int32 as a float: refused');
}

// Malformed frames, each counted once in SYS_STATUS.errors_comm.
async function malformedChecks(gcs) {
  const before = (await nextOf(gcs, 'SYS_STATUS')).errorsComm;
  const hb = gcs.protocol.serialize(new common.Ping(), 0);
  const badCrc = Buffer.from(hb); badCrc[badCrc.length - 1] ^= 0xff;
  await gcs.sendRaw(badCrc);
  await gcs.sendRaw(hb.subarray(0, 8));  // truncated
  const unknown = Buffer.from(hb); unknown[7] = 0x0f; unknown[8] = 0x27;  // message id 9999
  await gcs.sendRaw(unknown);
  const wrong = new common.CommandLong();
  wrong.targetSystem = 99; wrong.targetComponent = 1; wrong.command = MAV.ARM; wrong._param1 = 1;
  let acked = false;
  const l = (n, d) => { if (n === 'COMMAND_ACK' && d.command === MAV.ARM) acked = true; };
  gcs.listeners.add(l);
  await gcs.send(wrong);
  const after = await nextOf(gcs, 'SYS_STATUS', (d) => d.errorsComm >= before + 4, 4000).catch(() => null);
  gcs.listeners.delete(l);
  check(after !== null && after.errorsComm === before + 4, `bad checksum, truncated, unknown id, wrong target: errors_comm ${before} -> ${after?.errorsComm}`);
  check(!acked, 'a command for another system is not answered');
}

async function flight(gcs) {
  let r = await gcs.command(MAV.ARM, [1]);
  check(r.ack.result === 0, `arm: COMMAND_ACK ${r.ack.result} in ${r.ms.toFixed(1)} ms`);
  const armed = await nextOf(gcs, 'HEARTBEAT', (d) => (d.baseMode & 128) !== 0, 3000).catch(() => null);
  check(armed !== null, 'HEARTBEAT shows armed');
  const dds = ddsGcs('disarm');
  const ddsDisarmed = await nextOf(gcs, 'HEARTBEAT', (d) => (d.baseMode & 128) === 0, 5000).catch(() => null);
  check(dds === 0 && ddsDisarmed !== null, `apflight-gcs disarm over DDS (exit ${dds}): MAVLink sees the vehicle disarmed`);
  r = await gcs.command(MAV.ARM, [1]);
  check(r.ack.result === 0, 'armed again');
  r = await gcs.command(MAV.TAKEOFF, [0, 0, 0, 0, 0, 0, NaN]);
  check(r.ack.result === 0, `take-off: COMMAND_ACK ${r.ack.result}`);
  const hold = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === 3, 30000).catch(() => null);
  check(hold !== null, 'take-off ends in hold (custom_mode 3)');
  const pos = await nextOf(gcs, 'LOCAL_POSITION_NED');
  check(pos.z < -2.5 && pos.z > -3.5, `holds the take-off height set at run time (3 m): z ${pos.z.toFixed(2)} m`);
  const ext = await nextOf(gcs, 'EXTENDED_SYS_STATE');
  check(ext.landedState === 2 && ext.vtolState === 3, `EXTENDED_SYS_STATE in air, multicopter: ${ext.landedState}, ${ext.vtolState}`);
  // The simulated 4S pack in the hover: under load below its 16.8 V, drawing motor current.
  const bat = await nextOf(gcs, 'BATTERY_STATUS');
  const sys = await nextOf(gcs, 'SYS_STATUS');
  check(bat.voltages[0] > 13200 && bat.voltages[0] < 16800 && bat.currentBattery > 500 &&
        bat.batteryRemaining > 0 && bat.batteryRemaining <= 100 && bat.currentConsumed >= 0,
        `BATTERY_STATUS in the hover: ${bat.voltages[0]} mV, ${bat.currentBattery} cA, ${bat.batteryRemaining} %, ${bat.currentConsumed} mAh`);
  check(Math.abs(sys.voltageBattery - bat.voltages[0]) < 500 && Math.abs(sys.batteryRemaining - bat.batteryRemaining) <= 1,
        `SYS_STATUS battery: ${sys.voltageBattery} mV, ${sys.batteryRemaining} %`);
  const notInFlight = statusText(gcs, /COM_TKO_HEIGHT: cannot change in flight/);
  await gcs.send(paramSetMessage('COM_TKO_HEIGHT', 4, PARAM_TYPE_REAL32));
  check(!!(await notInFlight.catch(() => null)), 'PARAM_SET in the air of a parameter not declared in_flight: refused');
  const rateEcho = nextOf(gcs, 'PARAM_VALUE', (d) => d.paramId === 'MAV_RATE_HUD');
  await gcs.send(paramSetMessage('MAV_RATE_HUD', 5, PARAM_TYPE_REAL32));
  check((await rateEcho).paramValue === 5, 'PARAM_SET in the air of an in_flight parameter: accepted');
  await linkLoss(gcs);
  const refusal = statusText(gcs, /command refused/);
  r = await gcs.command(MAV.ARM, [1]);
  check(r.ack.result === 2 && !!(await refusal.catch(() => null)), `arm in the air: DENIED (${r.ack.result}) with a STATUSTEXT`);
  const ddsRefusal = statusText(gcs, /command refused/, 60000);
  const ddsInAir = ddsGcs('disarm');
  check(ddsInAir !== 0 && !!(await ddsRefusal.catch(() => null)), `apflight-gcs disarm in the air: refused (exit ${ddsInAir}), STATUSTEXT on MAVLink`);
  await flood(gcs);
  r = await gcs.command(MAV.LAND);
  check(r.ack.result === 0, `land: COMMAND_ACK ${r.ack.result}`);
  const disarmed = await nextOf(gcs, 'HEARTBEAT', (d) => (d.baseMode & 128) === 0, 40000).catch(() => null);
  check(disarmed !== null, 'lands and disarms');
}

// A hover mission (5 m, 2 m above the hold: COM_MIS_DIST was set to 3 m on the ground) uploaded
// over DDS, started over MAVLink; the ground station then goes silent.
async function linkLoss(gcs) {
  const traj = `${out}/hover_trajectory.json`;
  const planned = run(planBin, ['--scenario', 'hover', '--out', traj]);
  const uploaded = ddsGcs('upload', traj);
  const r = await gcs.command(MAV.MISSION_START);
  const mission = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === 4, 5000).catch(() => null);
  check(planned === 0 && uploaded === 0 && r.ack.result === 0 && mission !== null,
    `mission uploaded over DDS (${planned}, ${uploaded}), started over MAVLink (ACK ${r.ack.result})`);
  const lost = statusText(gcs, /offboard link lost/, 15000);
  gcs.silent = true;
  const held = await lost.catch(() => null);
  const hold = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === 3, 5000).catch(() => null);
  gcs.silent = false;
  await gcs.heartbeat();
  check(held !== null && hold !== null, 'GCS heartbeats stop in the mission: link-loss failsafe to hold');
}

// 10 000 frames of garbage in about 1 s: the vehicle keeps holding and answering.
async function flood(gcs) {
  const ping = gcs.protocol.serialize(new common.Ping(), 0);
  ping[ping.length - 1] ^= 0xff;
  const before = (await nextOf(gcs, 'SYS_STATUS')).errorsComm;
  for (let i = 0; i < 100; i += 1) {
    await Promise.all(Array.from({ length: 100 }, () => gcs.sendRaw(ping)));
    await new Promise((res) => setTimeout(res, 10));
  }
  const after = (await nextOf(gcs, 'SYS_STATUS')).errorsComm;
  const pos = await nextOf(gcs, 'LOCAL_POSITION_NED');
  const hb = await nextOf(gcs, 'HEARTBEAT');
  check(after > before && hb.customMode === 3 && pos.z < -2.5, `flood of 10 000 bad frames: counted (${before} -> ${after}), still in hold at z ${pos.z.toFixed(2)} m`);
}

async function main() {
  const v = await startVehicle(sitl, out, { args: ['--time-factor', '2', '--max-time', '300'] });
  ddsDomain = v.domain;
  const gcs = new Gcs({ vehicle: { address: '127.0.0.1', port: v.port } });
  await gcs.ready;
  const beat = setInterval(() => { if (!gcs.silent) gcs.heartbeat(); }, 250);
  try {
    await gcs.heartbeat();
    await new Promise((res) => setTimeout(res, 3000));
    for (const name of TELEMETRY) check((gcs.counts.get(name) || 0) > 0, `receives ${name}`);
    const hb = await nextOf(gcs, 'HEARTBEAT');
    check(hb.type === 20 && hb.customMode === 0, `HEARTBEAT: MAV_TYPE ${hb.type}, disarmed`);
    check((v.defaultGcs.counts.get('HEARTBEAT') || 0) > 0, 'a second ground station on MAV_GCS_PORT receives too');
    await paramChecks(gcs);
    await malformedChecks(gcs);
    await flight(gcs);
    const code = await Promise.race([v.exited, new Promise((res) => setTimeout(() => res('running'), 20000))]);
    check(code === 0, `the vehicle exits after landing with status ${code}`);
  } catch (e) {
    check(false, `unexpected: ${e.message}`);
  } finally {
    clearInterval(beat);
    v.proc.kill('SIGTERM');
  }
  check(gcs.invalidFrames === 0 && v.defaultGcs.invalidFrames === 0, `node-mavlink rejected ${gcs.invalidFrames + v.defaultGcs.invalidFrames} of ${gcs.validFrames + v.defaultGcs.validFrames} frames`);
  check(gcs.undecoded === 0, 'every frame decodes as a common message');
  gcs.close();
  v.defaultGcs.close();
  console.log(failures.length === 0 ? 'PASS' : `FAILED: ${failures.length}`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main();
