// Browser test of `skillsynth console` (issue 17): headless Chromium from
// Debian driven by playwright-core, against a real `skillsynth-rt --hal mock`
// over loopback DDS. The page loads and shows the controller; a slider moves
// a joint of the mock and the plots move; a second browser watches but
// cannot steer; a click on ESTOP puts the controller in ESTOP (timed, and
// checked with `skillsynth status`); `skillsynth teleop` fed by
// `mocap-replay` with injected faults takes over the hand and the page's
// teleop counters move with the stream; a tape is uploaded, loaded from a
// path, prepared (speed-up 2) and played, and a joint of the mock follows
// it, while the watching browser cannot play it. Screenshots go to --shots.
//
//   node tests/browser/console_test.mjs --build build/ci --source . [--shots DIR]
//
// Exit 0 pass, 1 fail, 77 skipped (no chromium or no playwright-core; ctest
// reports SKIPPED with the reason printed).

import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, openSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const build = path.resolve(args.build || 'build/ci');
const source = path.resolve(args.source || '.');
const shots = path.resolve(args.shots || path.join(build, 'tests/browser'));
// A domain and a port of its own: worktrees on one machine run this test at once.
const domain = args.domain || String(190 + (process.pid % 40));
const port = args.port || String(18400 + (process.pid % 500));
const ESTOP_BOUND_MS = 1000;
const udpPort = String(Number(port) + 1000);

const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => existsSync(p));
if (!chromium) {
  console.log('SKIPPED: no chromium (Debian package `chromium`, installed by scripts/setup)');
  process.exit(77);
}
let playwright;
try {
  playwright = createRequire(import.meta.url)('playwright-core');
} catch {
  console.log('SKIPPED: playwright-core not installed (scripts/setup runs npm ci in tests/browser)');
  process.exit(77);
}

mkdirSync(shots, { recursive: true });
const env = { ...process.env, CYCLONEDDS_URI: `file://${source}/config/dds/loopback.xml` };
const children = [];
function start(name, argv) {
  const log = openSync(path.join(shots, `${name}.log`), 'w');
  const child = spawn(argv[0], argv.slice(1), { env, cwd: source, stdio: ['ignore', log, log] });
  children.push(child);
  return child;
}
function cleanup() {
  for (const c of children) if (c.exitCode === null) c.kill('SIGTERM');
}
process.on('exit', cleanup);

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const results = {};
let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}
function status() {
  const out = execFileSync(path.join(build, 'host/cli/skillsynth'), ['status', '--domain', domain, '--json'], { env, cwd: source });
  return JSON.parse(out.toString());
}

const rt = path.join(build, 'rt/app/skillsynth-rt');
start('rt', [rt, '--hal', 'mock', '--mock-referenced', '--source', 'dds', '--domain', domain,
  '--allow-non-rt', '--duration', '300']);
start('console', [path.join(build, 'host/cli/skillsynth'), 'console', '--port', port, '--domain', domain]);

const url = `http://127.0.0.1:${port}/`;
for (let i = 0; ; i++) {
  try { if ((await fetch(url)).ok) break; } catch { /* not up yet */ }
  if (i > 200) { console.log(`FAIL console never served ${url}; see ${shots}/console.log`); process.exit(1); }
  await sleep(100);
}

const browser = await playwright.chromium.launch({ executablePath: chromium, headless: true, args: ['--no-sandbox'] });
try {
  const a = await (await browser.newContext({ viewport: { width: 1400, height: 1000 } })).newPage();
  a.on('pageerror', (e) => check(false, `page error in A: ${e.message}`));
  await a.goto(url);
  await a.waitForFunction(() => document.getElementById('state').textContent === 'DISABLED', null, { timeout: 15000 });
  await a.waitForFunction(() => window.consoleStats.snapshots > 10, null, { timeout: 10000 });
  check(await a.locator('#plots canvas').count() === 10, 'page loads: 5 fingers x (angles, currents) canvases');
  check((await a.textContent('#owner')) === 'nobody steers', 'nobody steers at first');

  const reply = async (page, fn) => {
    const n = await page.evaluate(() => window.consoleStats.replies.length);
    await fn();
    await page.waitForFunction((k) => window.consoleStats.replies.length > k, n, { timeout: 10000 });
    return page.evaluate(() => window.consoleStats.lastReply);
  };
  let r = await reply(a, () => a.click('#btn-take'));
  check(r.ok === true, 'browser A takes the control');
  r = await reply(a, () => a.click('#btn-enable'));
  check(r.ok === true, `A: enable accepted (${r.reason || 'ok'})`);
  await a.waitForFunction(() => document.getElementById('state').textContent === 'ENABLED', null, { timeout: 15000 });

  // A slider moves a joint of the mock, and the plots move with it.
  const joint = 'index_prox';
  const before = parseFloat(await a.textContent(`#value-${joint}`));
  const plotBefore = await a.evaluate(() => document.getElementById('plot-angles-index').toDataURL());
  const target = before + 0.3;
  const t0 = Date.now();
  await a.evaluate(([j, v]) => {
    const s = document.getElementById(`slider-${j}`);
    s.value = v; s.dispatchEvent(new Event('input'));
  }, [joint, String(target)]);
  await a.waitForFunction(([j, v]) => Math.abs(parseFloat(document.getElementById(`value-${j}`).textContent) - v) < 0.02,
    [joint, target], { timeout: 10000 });
  results.slider_settle_ms = Date.now() - t0;
  const after = parseFloat(await a.textContent(`#value-${joint}`));
  check(Math.abs(after - target) < 0.02, `slider moved ${joint} of the mock ${before.toFixed(3)} -> ${after.toFixed(3)} rad (target ${target.toFixed(3)}) in ${results.slider_settle_ms} ms`);
  await sleep(300);
  const plotAfter = await a.evaluate(() => document.getElementById('plot-angles-index').toDataURL());
  check(plotBefore !== plotAfter, 'the index finger\'s angle plot moved');
  await a.screenshot({ path: path.join(shots, 'console_a_steering.png'), fullPage: true });

  // A second browser watches, cannot steer.
  const b = await (await browser.newContext({ viewport: { width: 1400, height: 1000 } })).newPage();
  await b.goto(url);
  await b.waitForFunction(() => window.consoleStats.snapshots > 5, null, { timeout: 10000 });
  check((await b.textContent('#owner')).includes('steers (you watch)'), `B sees: ${await b.textContent('#owner')}`);
  check(await b.isDisabled('#btn-take') && await b.isDisabled('#btn-enable'), 'B: take and enable buttons disabled');
  r = await reply(b, () => b.evaluate(() => ws.send(JSON.stringify({ op: 'take' }))));
  check(r.ok === false, `B: take refused by the server (${r.reason})`);
  r = await reply(b, () => b.evaluate(() => ws.send(JSON.stringify({ op: 'command', kind: 'hold' }))));
  check(r.ok === false, `B: hold refused by the server (${r.reason})`);
  r = await reply(b, () => b.evaluate(() => ws.send(JSON.stringify({ op: 'slider', joint: 4, rad: 0.0 }))));
  check(r.ok === false, `B: slider refused by the server (${r.reason})`);
  await sleep(800);
  const still = parseFloat(await a.textContent(`#value-${joint}`));
  check(Math.abs(still - target) < 0.02, `${joint} stayed at ${still.toFixed(3)} rad after B's attempts`);
  await b.screenshot({ path: path.join(shots, 'console_b_watching.png'), fullPage: true });

  // Teleoperation: A lets go, teleop enables and streams a replayed take
  // with faults (every 25th packet lost, the index tip occluded for 15
  // frames, a jump of the middle tip), and the page shows its counters live.
  r = await reply(a, () => a.click('#btn-release'));
  check(r.ok === true, 'A releases the control');
  const cli = path.join(build, 'host/cli/skillsynth');
  const take = path.join(shots, 'teleop_take.tsv');
  const calib = path.join(shots, 'teleop_calib.yaml');
  execFileSync(cli, ['mocap-synth', '-o', take, '--calib-out', calib, '--duration', '5', '--rate', '30'], { env, cwd: source });
  const teleop = start('teleop', [cli, 'teleop', '--calib', calib, '--labels', take, '--tip', 'thumb=Thumb',
    '--tip', 'index=Index', '--tip', 'middle=Middle', '--listen', `127.0.0.1:${udpPort}`, '--domain', domain,
    '--robot', 'gifu_hand', '--enable', '--idle-exit', '1', '--wait', '20']);
  const teleopExit = new Promise((res) => teleop.on('exit', (code) => res(code)));
  await a.waitForFunction(() => window.consoleStats.teleop && window.consoleStats.teleop.phase === 'waiting', null, { timeout: 30000 });
  check(true, 'the page shows the teleop session waiting for the stream');
  start('replay', [cli, 'mocap-replay', take, '--to', `127.0.0.1:${udpPort}`, '--drop-every', '25',
    '--occlude', 'Index@52:66', '--jump', 'Middle@110:80']);
  await a.waitForFunction(() => window.consoleStats.teleop && window.consoleStats.teleop.frames > 20, null, { timeout: 10000 });
  const early = await a.evaluate(() => window.consoleStats.teleop);
  await a.waitForFunction(() => window.consoleStats.teleop.frames > 80 && window.consoleStats.teleop.tip_occluded > 0, null, { timeout: 10000 });
  const mid = await a.evaluate(() => window.consoleStats.teleop);
  check(mid.frames > early.frames && mid.phase === 'streaming', `teleop frames move on the page: ${early.frames} -> ${mid.frames} (${mid.phase})`);
  check(mid.frame_rate_hz > 20 && mid.frame_rate_hz < 40, `frame rate ${mid.frame_rate_hz} Hz (30 sent, every 25th lost)`);
  check(mid.lost_frames > early.lost_frames, `lost packets move: ${early.lost_frames} -> ${mid.lost_frames}`);
  check(mid.tip_occluded > 0 && mid.extrapolated + mid.held > 0, `occluded ${mid.tip_occluded}, extrapolated ${mid.extrapolated}, held ${mid.held}`);
  check(mid.received_to_applied.p50_us > 0, `received -> applied p50 ${mid.received_to_applied.p50_us.toFixed(0)} us on the page`);
  check((await a.textContent('#teleop-phase')).startsWith('streaming'), `teleop panel: ${await a.textContent('#teleop-phase')}`);
  check((await a.textContent('#owner')) === 'teleop steers (you watch)', `owner while teleop streams: ${await a.textContent('#owner')}`);
  await a.waitForFunction(() => window.consoleStats.teleop.jumps > 0, null, { timeout: 10000 });
  await sleep(500);
  await a.screenshot({ path: path.join(shots, 'console_teleop.png'), fullPage: true });
  const code = await teleopExit;
  await a.waitForFunction(() => window.consoleStats.teleop.phase === 'done', null, { timeout: 15000 });
  const end = await a.evaluate(() => window.consoleStats.teleop);
  check(code === 0, `teleop exited ${code}`);
  // 151 frames sent, every 25th dropped (6), none reaching teleop late.
  check(end.frames === 145 && end.lost_frames === 6 && end.tip_occluded === 15 && end.jumps === 1,
    `final counters on the page: frames ${end.frames}, lost ${end.lost_frames}, occluded ${end.tip_occluded}, jumps ${end.jumps}`);
  results.teleop = end;

  // The tape: A takes the control again, uploads a tape and loads one from
  // a path, prepares it, and plays it; B sees the plot but cannot play.
  r = await reply(a, () => a.click('#btn-take'));
  check(r.ok === true, 'A takes the control again');
  r = await reply(a, () => a.click('#btn-enable'));
  check(r.ok === true, `A: enable after teleop (${r.reason || 'ok'})`);
  await a.waitForFunction(() => document.getElementById('state').textContent === 'ENABLED', null, { timeout: 15000 });
  let upload = 't,index_prox_deg\n';
  for (let i = 0; i < 90; i++) upload += `${(i / 30).toFixed(6)},${(20 + 15 * Math.sin(i / 10)).toFixed(4)}\n`;
  r = await reply(a, () => a.setInputFiles('#tape-file', { name: 'upload.csv', mimeType: 'text/csv', buffer: Buffer.from(upload) }));
  check(r.ok === true, `an uploaded tape loads (${r.reason || 'ok'})`);
  await a.waitForFunction(() => window.consoleStats.tape && window.consoleStats.tape.name === 'upload.csv', null, { timeout: 15000 });
  check((await a.evaluate(() => window.consoleStats.tape)).held_joints === 15, 'upload: one joint played, 15 held');
  await a.fill('#tape-path', path.join(source, 'config/tapes/none.csv'));
  r = await reply(a, () => a.click('#btn-tape-load'));
  check(r.ok === false && r.reason.includes('none.csv'), `a missing path is refused naming it (${r.reason})`);
  await a.fill('#tape-path', path.join(source, 'config/tapes/swap_seed1.csv'));
  r = await reply(a, () => a.click('#btn-tape-load'));
  check(r.ok === true, `the shipped tape loads from its path (${r.reason || 'ok'})`);
  await a.fill('#tape-speedup', '2');
  r = await reply(a, () => a.click('#btn-tape-prepare'));
  check(r.ok === true, `prepare with speed-up 2, smoothing, kicks (${r.reason || 'ok'})`);
  await a.waitForFunction(() => window.consoleStats.tape.prepared && document.getElementById('tape-summary').textContent.includes('prepared'), null, { timeout: 15000 });
  const tape = await a.evaluate(() => window.consoleStats.tape);
  // 225 samples at 30 Hz (7.5 s) -> about 3.75 s at speed-up 2 (after the idle crop).
  check(tape.duration_s > 3 && tape.duration_s < 3.9 && tape.options.speedup === 2, `prepared: ${tape.samples} samples, ${tape.duration_s.toFixed(2)} s at ${tape.rate_hz} Hz, ${tape.kicks} kicks`);
  await a.waitForFunction(() => tapeView.plot && tapeView.plot.prepared && tapeView.plot.series.length === 16, null, { timeout: 15000 });
  const plot = await a.evaluate(() => tapeView.plot);
  let best = 0, bestJoint = '', bestLo = 0, bestHi = 0;
  for (const sr of plot.series) {
    const lo = Math.min(...sr.rad), hi = Math.max(...sr.rad);
    if (hi - lo > best) { best = hi - lo; bestJoint = sr.joint; bestLo = lo; bestHi = hi; }
  }
  check(best > 0.2, `the plot of what will be sent: 16 joints, ${bestJoint} spans ${best.toFixed(2)} rad`);
  await b.waitForFunction(() => tapeView.plot && tapeView.plot.prepared, null, { timeout: 15000 });
  r = await reply(b, () => b.evaluate(() => ws.send(JSON.stringify({ op: 'tape_play' }))));
  check(r.ok === false, `B: play refused by the server (${r.reason})`);
  const jointIndex = await a.evaluate((j) => view.joints.indexOf(j), bestJoint);
  await a.evaluate((i) => {
    window.tapeSeen = { lo: Infinity, hi: -Infinity, playing: 0 };
    window.tapeWatch = setInterval(() => {
      const t = window.consoleStats.tape;
      if (t && t.playing) window.tapeSeen.playing++;
      const v = parseFloat(document.getElementById(`value-${view.joints[i]}`).textContent);
      if (t && t.playing && !t.lead_in && isFinite(v)) { window.tapeSeen.lo = Math.min(window.tapeSeen.lo, v); window.tapeSeen.hi = Math.max(window.tapeSeen.hi, v); }
    }, 50);
  }, jointIndex);
  // The sliders' stream is the console's: on this shared machine a stall of
  // more than 0.2 s can still put the controller in HOLD before the play.
  if ((await a.textContent('#state')) !== 'ENABLED') {
    console.log(`note: the controller is in ${await a.textContent('#state')} before the play; enabling again`);
    r = await reply(a, () => a.click('#btn-enable'));
    await a.waitForFunction(() => document.getElementById('state').textContent === 'ENABLED', null, { timeout: 15000 });
  }
  r = await reply(a, () => a.click('#btn-tape-play'));
  check(r.ok === true, `A: play (${r.reason || 'ok'})`);
  // First to the tape's start at the sliders' rate (0.5 rad/s), then the tape.
  await a.waitForFunction(() => window.consoleStats.tape.playing && window.consoleStats.tape.sample > 40, null, { timeout: 15000 });
  await a.screenshot({ path: path.join(shots, 'console_tape_playing.png'), fullPage: true });
  await a.waitForFunction(() => !window.consoleStats.tape.playing, null, { timeout: 10000 });
  const seen = await a.evaluate(() => { clearInterval(window.tapeWatch); return window.tapeSeen; });
  check(seen.hi - seen.lo > 0.7 * best, `the mock's ${bestJoint} followed the tape: ${seen.lo.toFixed(2)}..${seen.hi.toFixed(2)} rad measured, ${bestLo.toFixed(2)}..${bestHi.toFixed(2)} sent`);
  await a.waitForFunction(() => document.getElementById('state').textContent === 'HOLD', null, { timeout: 15000 });
  check(true, 'the tape ended and the controller holds');

  // ESTOP: click -> the page shows ESTOP (its 20 Hz snapshot), and the controller is in ESTOP.
  // Timed in the page: the click event -> the first snapshot showing ESTOP.
  await a.evaluate(() => {
    document.getElementById('btn-estop').addEventListener('click', () => { window.estopClickMs = performance.now(); });
    new MutationObserver(() => {
      if (document.getElementById('state').textContent === 'ESTOP' && !window.estopShownMs) window.estopShownMs = performance.now();
    }).observe(document.getElementById('state'), { childList: true, characterData: true, subtree: true });
  });
  r = await reply(a, () => a.click('#btn-estop'));
  await a.waitForFunction(() => window.estopShownMs !== undefined, null, { timeout: 15000 });
  results.estop_click_to_page_ms = await a.evaluate(() => window.estopShownMs - window.estopClickMs);
  results.estop_ack_ms = r.ack_ms;
  const st = status();
  check(r.ok === true, `estop accepted, acknowledged in ${r.ack_ms.toFixed(1)} ms`);
  check(results.estop_click_to_page_ms < ESTOP_BOUND_MS,
    `click -> page shows ESTOP in ${results.estop_click_to_page_ms.toFixed(1)} ms (bound ${ESTOP_BOUND_MS} ms)`);
  check(st.state === 'ESTOP', `skillsynth status: ${st.state}`);
  await a.screenshot({ path: path.join(shots, 'console_a_estop.png'), fullPage: true });
} finally {
  await browser.close();
  cleanup();
}
console.log(JSON.stringify({ result: failures ? 'failed' : 'passed', ...results, screenshots: shots }));
process.exit(failures ? 1 : 0);
