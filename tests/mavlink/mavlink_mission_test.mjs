// SPDX-License-Identifier: BSD-3-Clause
// The MAVLink mission protocol against an independent implementation (node-mavlink): a SITL
// vehicle (--offboard) refuses a mission with an unsupported item and one the planner cannot
// fly (with the planner's reason in a STATUSTEXT), denies a second ground station during an
// upload, accepts a waypoint route planned onboard, returns it on download, flies it, returns
// to launch (replanned in flight) on MAV_CMD_NAV_RETURN_TO_LAUNCH, repositions, lands and
// disarms. Stray mission messages are ignored.
//   node mavlink_mission_test.mjs APFLIGHT_SITL OUT_DIR
import { common, downloadMission, Gcs, missionItem, uploadMission } from '../../tools/mavlink_client/gcs.mjs';
import { startVehicle } from './vehicle_process.mjs';

const [sitl, out] = process.argv.slice(2);
const failures = [];
function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures.push(what);
}
const MAV = { WAYPOINT: 16, LOITER_TURNS: 18, RTL: 20, LAND: 21, TAKEOFF: 22, CHANGE_SPEED: 178, REPOSITION: 192, MISSION_START: 300, ARM: 400 };
const RESULT = { ACCEPTED: 0, ERROR: 1, UNSUPPORTED: 3, DENIED: 14 };
const HEIGHT_M = 10;
const CUSTOM_MODE = { HOLD: 3, MISSION: 4 };

const nextOf = (gcs, name, pred = () => true, ms = 5000) => gcs.waitFor((n, d) => n === name && pred(d), ms, name).then((r) => r.data);
const statusText = (gcs, re, ms = 5000) => gcs.waitFor((n, d) => n === 'STATUSTEXT' && re.test(d.text), ms, `STATUSTEXT ${re}`).then((r) => r.data.text);

// A 150 m route at 8 m/s: a 90 deg turn, a climb of 2 m, the end 40 m back west of the turn.
function route(home) {
  return [
    missionItem(MAV.TAKEOFF, home, { heightM: HEIGHT_M }),
    missionItem(MAV.CHANGE_SPEED, home, { params: [1, 8] }),
    missionItem(MAV.WAYPOINT, home, { northM: 60, heightM: 12, params: [0, 5] }),
    missionItem(MAV.WAYPOINT, home, { northM: 60, eastM: 50, heightM: 12, params: [0, 5] }),
    missionItem(MAV.WAYPOINT, home, { northM: 20, eastM: 50, heightM: 12 }),
  ];
}

async function refusals(gcs, other, home) {
  let r = await uploadMission(gcs, [missionItem(MAV.WAYPOINT, home, { northM: 50, heightM: 10 }),
    missionItem(MAV.LOITER_TURNS, home, { northM: 80, heightM: 10 })]);
  check(r.ack.type === RESULT.UNSUPPORTED, `mission with NAV_LOITER_TURNS: MISSION_ACK ${r.ack.type} (MAV_MISSION_UNSUPPORTED)`);
  const why = statusText(gcs, /refused by the planner: .*repeats/);
  r = await uploadMission(gcs, [missionItem(MAV.TAKEOFF, home, { heightM: HEIGHT_M }),
    missionItem(MAV.WAYPOINT, home, { northM: 50, heightM: 10 }),
    missionItem(MAV.WAYPOINT, home, { northM: 50, heightM: 10 })]);
  const text = await why.catch(() => '');
  check(r.ack.type === RESULT.ERROR && /repeats the point/.test(text), `repeated point: MISSION_ACK ${r.ack.type}, "${text}"`);
  // A second ground station while the first one's upload is open.
  const first = gcs.waitFor((n) => n === 'MISSION_REQUEST_INT', 3000, 'MISSION_REQUEST_INT 0');
  const count = new common.MissionCount();
  count.targetSystem = 1; count.targetComponent = 1; count.count = 2;
  await gcs.send(count);
  await first;
  const denied = await uploadMission(other, route(home), { timeoutMs: 3000 }).catch(() => null);
  check(denied?.ack.type === RESULT.DENIED, `a second ground station during an upload: MISSION_ACK ${denied?.ack.type} (MAV_MISSION_DENIED)`);
  const cancel = new common.MissionAck();
  cancel.targetSystem = 1; cancel.targetComponent = 1; cancel.type = 15;  // OPERATION_CANCELLED
  await gcs.send(cancel);
  // Stray: an item nobody asked for, a request with no download open.
  const stray = missionItem(MAV.WAYPOINT, home, { northM: 5, heightM: 5 });
  stray.seq = 7;
  await gcs.send(stray);
  const req = new common.MissionRequestInt();
  req.targetSystem = 1; req.targetComponent = 1; req.seq = 3;
  let answered = false;
  const l = (n) => { if (n === 'MISSION_ITEM_INT' || n === 'MISSION_REQUEST_INT') answered = true; };
  gcs.listeners.add(l);
  await gcs.send(req);
  await nextOf(gcs, 'HEARTBEAT');
  gcs.listeners.delete(l);
  check(!answered, 'a stray MISSION_ITEM_INT and MISSION_REQUEST_INT are not followed');
  // Return to launch on the ground: the planner's refusal is the COMMAND_ACK.
  const rtlWhy = statusText(gcs, /command 20 refused: goto and return need the vehicle in hold/);
  const rtl = await gcs.command(MAV.RTL);
  const rtlText = await rtlWhy.catch(() => '');
  check(rtl.ack.result === 2 && rtlText !== '', `RTL on the ground: COMMAND_ACK ${rtl.ack.result} (DENIED), "${rtlText}"`);
}

async function missionFlight(gcs, home) {
  const items = route(home);
  let up = await uploadMission(gcs, items);
  check(up.ack.type === RESULT.ACCEPTED && up.requests === items.length,
    `upload of ${items.length} items: MISSION_ACK ${up.ack.type} after ${up.requests} requests, ${up.ms.toFixed(0)} ms (planned onboard)`);
  const down = await downloadMission(gcs);
  check(down.length === items.length && down.every((d, i) => d.x === items[i].x && d.y === items[i].y && d.command === items[i].command),
    `download: ${down.length} items, the same commands and positions`);
  const reached = [];
  gcs.listeners.add((n, d) => { if (n === 'MISSION_ITEM_REACHED') reached.push(d.seq); });
  const current = await nextOf(gcs, 'MISSION_CURRENT');
  check(current.total === items.length && current.missionState === 2, `MISSION_CURRENT: ${current.total} items, state ${current.missionState} (not started)`);
  let r = await gcs.command(MAV.ARM, [1]);
  check(r.ack.result === 0, 'armed');
  r = await gcs.command(MAV.TAKEOFF, [0, 0, 0, 0, 0, 0, home.altM + HEIGHT_M]);
  const hold = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === CUSTOM_MODE.HOLD, 30000).catch(() => null);
  check(r.ack.result === 0 && hold !== null, `take-off to ${HEIGHT_M} m: hold`);
  r = await gcs.command(MAV.MISSION_START);
  const mission = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === CUSTOM_MODE.MISSION, 5000).catch(() => null);
  check(r.ack.result === 0 && mission !== null, `mission start: ACK ${r.ack.result}, in mission`);
  const far = await nextOf(gcs, 'LOCAL_POSITION_NED', (d) => d.x > 50 && d.y > 40, 60000).catch(() => null);
  check(far !== null, `flies the route through its turn: ${far ? `x ${far.x.toFixed(1)}, y ${far.y.toFixed(1)} m` : 'never past the turn'}`);
  const atTurn = reached.join();
  const flying = await nextOf(gcs, 'MISSION_CURRENT');  // 1 Hz: the vehicle may be a point further
  check(atTurn === '0,2' && flying.seq === reached[reached.length - 1] + 1 && flying.missionState === 3,
    `MISSION_ITEM_REACHED ${atTurn} past the turn, MISSION_CURRENT seq ${flying.seq} after ${reached.join()}, state ${flying.missionState} (active)`);
  r = await gcs.command(MAV.RTL, [], { timeoutMs: 3000 });
  const final = r.ack.result === 5 ? await nextOf(gcs, 'COMMAND_ACK', (d) => d.command === MAV.RTL && d.result !== 5, 12000) : r.ack;
  check(final.result === 0, `return to launch in flight: COMMAND_ACK ${r.ack.result}${r.ack.result === 5 ? ` then ${final.result}` : ''} in ${r.ms.toFixed(0)} ms`);
  const back = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === CUSTOM_MODE.HOLD, 60000).catch(() => null);
  const pos = await nextOf(gcs, 'LOCAL_POSITION_NED');
  const dist = Math.hypot(pos.x, pos.y, pos.z + HEIGHT_M);
  check(back !== null && dist < 2.0, `back over the take-off point in hold: ${dist.toFixed(2)} m from it`);
  // Reposition (COMMAND_INT, lat/lon/alt): a goto from hold, flown at once.
  const rep = new common.CommandInt();
  rep.targetSystem = 1; rep.targetComponent = 1; rep.command = MAV.REPOSITION; rep.frame = 6;
  const target = missionItem(MAV.WAYPOINT, home, { northM: 15, eastM: 5, heightM: HEIGHT_M });
  rep._param5 = target.x; rep._param6 = target.y; rep._param7 = HEIGHT_M;  // x, y, z in node-mavlink
  const acked = gcs.waitFor((n, d) => n === 'COMMAND_ACK' && d.command === MAV.REPOSITION && d.result !== 5, 12000, 'reposition ACK');
  await gcs.send(rep);
  const repAck = (await acked).data;
  const there = await nextOf(gcs, 'LOCAL_POSITION_NED', (d) => Math.hypot(d.x - 15, d.y - 5) < 1.5, 40000).catch(() => null);
  check(repAck.result === 0 && there !== null, `reposition 15 m N, 5 m E: ACK ${repAck.result}, ${there ? 'reached' : 'not reached'}`);
  await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === CUSTOM_MODE.HOLD, 30000).catch(() => null);
  // Uploaded in hold: the route starts at the hold point; it ends in NAV_LAND, so it lands.
  up = await uploadMission(gcs, [missionItem(MAV.WAYPOINT, home, { northM: 45, eastM: 5, heightM: HEIGHT_M }),
    missionItem(MAV.LAND, home, { northM: 60, eastM: 5 })]);
  reached.length = 0;
  r = await gcs.command(MAV.MISSION_START);
  check(up.ack.type === RESULT.ACCEPTED && r.ack.result === 0, `in hold: a mission ending in NAV_LAND uploaded (${up.ack.type}) and started (${r.ack.result})`);
  const landing = await nextOf(gcs, 'HEARTBEAT', (d) => d.customMode === 5, 40000).catch(() => null);
  const landed = await nextOf(gcs, 'LOCAL_POSITION_NED');
  const disarmed = await nextOf(gcs, 'HEARTBEAT', (d) => (d.baseMode & 128) === 0, 40000).catch(() => null);
  const end = await nextOf(gcs, 'LOCAL_POSITION_NED');
  check(reached.join() === '0,1', `MISSION_ITEM_REACHED ${reached.join()} (the point, the landing point)`);
  check(landing !== null && disarmed !== null && Math.hypot(landed.x - 60, landed.y - 5) < 2.0,
    `lands at the NAV_LAND point by itself (${landed.x.toFixed(1)}, ${landed.y.toFixed(1)}) and disarms at z ${end.z.toFixed(2)} m`);
}

async function main() {
  const v = await startVehicle(sitl, out, { args: ['--time-factor', '2', '--max-time', '300'] });
  const gcs = new Gcs({ vehicle: { address: '127.0.0.1', port: v.port } });
  await gcs.ready;
  gcs.listeners.add((n, d) => { if (n === 'STATUSTEXT' && d.text.length !== 50) console.log(`  STATUSTEXT: ${d.text}`); });
  const beat = setInterval(() => { gcs.heartbeat(); v.defaultGcs.heartbeat(); }, 250);
  try {
    await gcs.heartbeat();
    const g = await nextOf(gcs, 'GLOBAL_POSITION_INT');
    const home = { latDeg: g.lat * 1e-7, lonDeg: g.lon * 1e-7, altM: (g.alt - g.relativeAlt) * 1e-3 };
    await refusals(gcs, v.defaultGcs, home);
    await missionFlight(gcs, home);
  } catch (e) {
    check(false, `unexpected: ${e.message}`);
  } finally {
    clearInterval(beat);
    v.proc.kill('SIGTERM');
  }
  check(gcs.invalidFrames === 0, `node-mavlink rejected ${gcs.invalidFrames} of ${gcs.validFrames} frames`);
  gcs.close();
  v.defaultGcs.close();
  console.log(failures.length === 0 ? 'PASS' : `FAILED: ${failures.length}`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main();
