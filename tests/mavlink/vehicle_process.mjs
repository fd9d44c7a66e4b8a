// SPDX-License-Identifier: BSD-3-Clause
// Starts apflight-sitl (--offboard unless scripted) with its MAVLink link on a free loopback
// port and a ground station on the vehicle's default GCS port (MAV_GCS_PORT); shared by the
// MAVLink flight test and the measurement program.
import { spawn } from 'node:child_process';
import { Gcs } from '../../tools/mavlink_client/gcs.mjs';

function randomPort() { return 20000 + Math.floor(Math.random() * 40000); }

// Resolves { proc, port, domain (DDS), defaultGcs, exited } once the default GCS hears a HEARTBEAT.
export async function startVehicle(sitl, out, { args = [], params = [], scripted = false } = {}) {
  for (let attempt = 0; attempt < 4; attempt += 1) {
    const defaultGcs = new Gcs();
    const gcsPort = await defaultGcs.ready;
    const port = randomPort();
    const domain = 1 + Math.floor(Math.random() * 200);
    const all = [...(scripted ? [] : ['--offboard']), '--quiet', '--no-plots', '--out', out, ...args,
      '--param', `MAV_UDP_PORT=${port}`, '--param', `MAV_GCS_PORT=${gcsPort}`,
      '--param', `DDS_DOMAIN=${domain}`,
      ...params.flatMap((p) => ['--param', p])];
    const proc = spawn(sitl, all, { stdio: ['ignore', 'inherit', 'pipe'] });
    let stderr = '';
    let portTaken;
    const taken = new Promise((resolve) => { portTaken = resolve; });
    proc.stderr.on('data', (d) => {
      stderr += d;
      process.stderr.write(d);
      if (/bind UDP port/.test(stderr)) portTaken('port taken');
    });
    const exited = new Promise((resolve) => proc.on('exit', (code) => resolve(code)));
    const heard = defaultGcs.waitFor((n) => n === 'HEARTBEAT', 20000, 'the first HEARTBEAT').then(() => 'up');
    const result = await Promise.race([heard, taken, exited.then(() => 'exited')]).catch((e) => e.message);
    if (result === 'up') {
      defaultGcs.vehicle = { address: '127.0.0.1', port };
      return { proc, port, domain, defaultGcs, exited };
    }
    defaultGcs.close();
    proc.kill('SIGTERM');
    if (!/bind UDP port/.test(stderr)) throw new Error(`vehicle did not start: ${result}`);
  }
  throw new Error('no free UDP port for the vehicle after 4 tries');
}
