// skillsynth operator console: one WebSocket to `skillsynth console`, which
// pushes a snapshot of the controller 20 times a second and answers requests
// (take/release the control, commands, sliders). The charts are drawn by hand
// on canvases: a 10 s window per finger, angles (measured solid, desired
// dashed) and motor currents.
'use strict';

const WINDOW_S = 10;
const COLOURS = ['#1565c0', '#c62828', '#2e7d32', '#6a1b9a'];
const token = new URLSearchParams(location.search).get('token');
const ws = new WebSocket(`ws://${location.host}/ws${token ? '?token=' + encodeURIComponent(token) : ''}`);

const view = { client: 0, joints: [], limits: [], fingers: [], history: [], owner: 0, state: '' };
window.consoleStats = { snapshots: 0, lastReply: null, replies: [] };

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function fingerOf(joint) { return joint.split('_')[0]; }

function build(hello) {
  view.client = hello.client;
  view.joints = hello.joints;
  view.limits = hello.limits;
  document.getElementById('robot').textContent = hello.robot || '';
  const groups = new Map();
  hello.joints.forEach((j, i) => {
    const f = fingerOf(j);
    if (!groups.has(f)) groups.set(f, []);
    groups.get(f).push(i);
  });
  view.fingers = [...groups.entries()].map(([name, idx]) => ({ name, idx }));
  const plots = document.getElementById('plots');
  plots.innerHTML = '';
  for (const f of view.fingers) {
    const box = el('div', { class: 'finger' });
    box.append(el('h3', {}, `${f.name}: angle (rad), desired dashed`));
    box.append(el('canvas', { id: `plot-angles-${f.name}`, width: 520, height: 130 }));
    box.append(el('h3', {}, `${f.name}: current (A)`));
    box.append(el('canvas', { id: `plot-current-${f.name}`, width: 520, height: 90 }));
    plots.append(box);
  }
  const sliders = document.getElementById('sliders');
  sliders.innerHTML = '';
  hello.joints.forEach((j, i) => {
    const [lo, hi] = hello.limits[i] || [-3.14, 3.14];
    const row = el('div', { class: 'slider' });
    row.append(el('label', { for: `slider-${j}` }, j));
    const s = el('input', { type: 'range', id: `slider-${j}`, min: lo, max: hi, step: 0.001, value: (lo + hi) / 2 });
    s.disabled = true;
    s.addEventListener('input', () => sendSlider(i, parseFloat(s.value)));
    row.append(s);
    row.append(el('span', { id: `value-${j}` }, '-'));
    sliders.append(row);
  });
}

// Sliders: at most 20 messages a second per joint; the last value always goes.
const pending = new Map();
let flushTimer = null;
function sendSlider(joint, rad) {
  pending.set(joint, rad);
  if (!flushTimer) {
    flushTimer = setTimeout(() => {
      for (const [j, r] of pending) ws.send(JSON.stringify({ op: 'slider', joint: j, rad: r }));
      pending.clear();
      flushTimer = null;
    }, 50);
  }
}

function send(op, extra = {}) { ws.send(JSON.stringify({ op, ...extra })); }

function drawSeries(canvas, series, lo, hi) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#dde'; ctx.lineWidth = 1;
  for (let k = 0; k <= 4; k++) { const y = (h * k) / 4; ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(w, y); ctx.stroke(); }
  ctx.fillStyle = '#667'; ctx.font = '10px sans-serif';
  ctx.fillText(hi.toFixed(2), 2, 10); ctx.fillText(lo.toFixed(2), 2, h - 2);
  if (view.history.length < 2) return;
  const t1 = view.history[view.history.length - 1].t, t0 = t1 - WINDOW_S;
  const span = hi - lo || 1;
  for (const s of series) {
    ctx.strokeStyle = s.colour; ctx.lineWidth = 1.5; ctx.setLineDash(s.dashed ? [5, 4] : []);
    ctx.beginPath();
    let first = true;
    for (const p of view.history) {
      if (p.t < t0) continue;
      const v = s.value(p);
      if (v === undefined) continue;
      const x = ((p.t - t0) / WINDOW_S) * w, y = h - ((v - lo) / span) * h;
      if (first) { ctx.moveTo(x, y); first = false; } else ctx.lineTo(x, y);
    }
    ctx.stroke();
  }
  ctx.setLineDash([]);
}

function range(values) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) { if (v < lo) lo = v; if (v > hi) hi = v; }
  if (!isFinite(lo)) return [-1, 1];
  const pad = Math.max(0.05, (hi - lo) * 0.1);
  return [lo - pad, hi + pad];
}

function redraw() {
  const recent = view.history;
  for (const f of view.fingers) {
    const angles = [], currents = [];
    for (const p of recent) for (const i of f.idx) {
      angles.push(p.position[i], p.reference[i]); currents.push(p.current[i]);
    }
    const [alo, ahi] = range(angles), [clo, chi] = range(currents);
    drawSeries(document.getElementById(`plot-angles-${f.name}`), f.idx.flatMap((i, k) => [
      { colour: COLOURS[k % 4], value: (p) => p.position[i] },
      { colour: COLOURS[k % 4], dashed: true, value: (p) => p.reference[i] },
    ]), alo, ahi);
    drawSeries(document.getElementById(`plot-current-${f.name}`), f.idx.map((i, k) => (
      { colour: COLOURS[k % 4], value: (p) => p.current[i] })), clo, chi);
  }
}

function showCounters(status) {
  const table = document.getElementById('counters');
  table.innerHTML = '';
  for (const [k, v] of Object.entries(status)) {
    if (typeof v === 'object') continue;
    const row = el('tr');
    row.append(el('td', {}, k), el('td', { id: `status-${k}` }, String(v)));
    table.append(row);
  }
}

// `skillsynth teleop`'s counters: each fault with its reaction (hold the
// finger, extrapolate at most N frames, then hold), the stream's losses,
// the frame rate and the recent latency.
const TELEOP_ROWS = [
  ['frames', (t) => t.frames],
  ['frame rate (Hz)', (t) => t.frame_rate_hz.toFixed(1)],
  ['lost packets', (t) => t.lost_frames],
  ['late packets', (t) => t.late_frames],
  ['occluded', (t) => t.tip_occluded + t.base_occluded],
  ['extrapolated', (t) => t.extrapolated],
  ['held', (t) => t.held],
  ['jumps', (t) => t.jumps],
  ['unreachable', (t) => t.unreachable],
  ['received -> applied p50/p99 (us)', (t) => `${t.received_to_applied.p50_us.toFixed(0)} / ${t.received_to_applied.p99_us.toFixed(0)}`],
  ['IK per frame p99 (us)', (t) => t.ik_per_frame.p99_us.toFixed(0)],
];
function showTeleop(t) {
  const phase = document.getElementById('teleop-phase');
  phase.textContent = `${t.phase}${t.failure ? ' (' + t.failure + ')' : ''}, ${t.fingers} finger(s)`;
  const table = document.getElementById('teleop');
  if (table.rows.length !== TELEOP_ROWS.length) {
    table.innerHTML = '';
    TELEOP_ROWS.forEach(([name], i) => {
      const row = el('tr');
      row.append(el('td', {}, name), el('td', { id: `teleop-${i}` }, '-'));
      table.append(row);
    });
  }
  TELEOP_ROWS.forEach(([, value], i) => { document.getElementById(`teleop-${i}`).textContent = String(value(t)); });
  window.consoleStats.teleop = t;
}

// The tape: what will be sent, one line per joint of the tape (rad) over
// the prepared time, kicks as grey ticks, the playing position as a bar.
const tapeView = { version: -1, plot: null, summary: null };
function drawTape() {
  const canvas = document.getElementById('plot-tape');
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  ctx.clearRect(0, 0, w, h);
  const p = tapeView.plot;
  if (!p || !p.t || p.t.length < 2) return;
  const t0 = p.t[0], t1 = p.t[p.t.length - 1], span = t1 - t0 || 1;
  const [lo, hi] = range(p.series.flatMap((s) => s.rad));
  ctx.fillStyle = '#667'; ctx.font = '10px sans-serif';
  ctx.fillText(`${hi.toFixed(2)} rad`, 2, 10); ctx.fillText(`${lo.toFixed(2)}`, 2, h - 12);
  ctx.fillText(`${t1.toFixed(1)} s`, w - 40, h - 2);
  ctx.strokeStyle = '#bbb';
  for (const k of p.kicks_s || []) { const x = ((k - t0) / span) * w; ctx.beginPath(); ctx.moveTo(x, h - 10); ctx.lineTo(x, h); ctx.stroke(); }
  p.series.forEach((s, k) => {
    ctx.strokeStyle = `hsl(${(k * 47) % 360}, 60%, 40%)`; ctx.lineWidth = 1.2; ctx.beginPath();
    s.rad.forEach((v, i) => { const x = ((p.t[i] - t0) / span) * w, y = h - ((v - lo) / (hi - lo)) * h; if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.stroke();
  });
  const sm = tapeView.summary;
  if (sm && sm.playing && sm.played_s !== undefined && sm.duration_s) {
    const x = (((sm.played_s % (sm.duration_s + 1 / sm.rate_hz)) ) / span) * w;
    ctx.strokeStyle = '#c62828'; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
  }
}
function showTape(t, steering) {
  tapeView.summary = t;
  window.consoleStats.tape = t;
  for (const id of ['btn-tape-load', 'btn-tape-prepare', 'btn-tape-play', 'btn-tape-stop', 'tape-file']) document.getElementById(id).disabled = !steering;
  const s = document.getElementById('tape-summary');
  if (!t.loaded) s.textContent = 'no tape (load one, prepare it, then play it while you hold the control)';
  else if (!t.prepared) s.textContent = `${t.name}: ${t.input_samples} samples, ${t.joints} joints (the raw tape below); prepare it to play`;
  else s.textContent = `${t.name}: prepared, ${t.samples} samples at ${t.rate_hz.toFixed(1)} Hz, ${t.duration_s.toFixed(2)} s, ` +
    `speed-up ${t.options.speedup}, ${t.options.smooth ? 'smoothed' : 'raw'}, ${t.options.kicks ? `${t.kicks} kicks kept` : 'no kicks'}${t.options.loop ? ', looped' : ''}` +
    `${t.held_joints ? `, ${t.held_joints} joints held` : ''}${t.lead_in ? ' - moving to the tape\'s first posture' : t.playing ? ` - playing sample ${t.sample}` : ''}`;
  if (t.version !== tapeView.version) { tapeView.version = t.version; send('tape_plot'); }
  drawTape();
}

let drawPending = false;
function onSnapshot(s) {
  window.consoleStats.snapshots++;
  view.owner = s.owner;
  const st = s.state || '?';
  const badge = document.getElementById('state');
  badge.textContent = st; badge.className = `state ${st}`;
  view.state = st;
  const steering = s.owner !== 0 && s.owner === view.client;
  document.getElementById('owner').textContent =
    steering ? 'you steer' : s.owner ? `client ${s.owner} steers (you watch)` :
    s.stream_owner ? `${s.stream_owner} steers (you watch)` : 'nobody steers';
  for (const id of ['btn-enable', 'btn-hold', 'btn-reset', 'btn-release']) document.getElementById(id).disabled = !steering;
  document.getElementById('btn-take').disabled = steering || s.owner !== 0;
  if (s.status) {
    document.getElementById('fault').textContent = s.status.fault && s.status.fault !== 'none' ? `fault: ${s.status.fault}` : '';
    showCounters(s.status);
  }
  if (s.teleop) showTeleop(s.teleop);
  if (s.tape) showTape(s.tape, steering);
  if (s.position) {
    view.history.push({ t: s.t, position: s.position, reference: s.reference, current: s.current });
    while (view.history.length > 2 && view.history[0].t < s.t - WINDOW_S - 1) view.history.shift();
    view.joints.forEach((j, i) => {
      const slider = document.getElementById(`slider-${j}`);
      slider.disabled = !steering;
      if (!steering || !s.streaming) slider.value = s.position[i];
      document.getElementById(`value-${j}`).textContent = s.position[i].toFixed(3);
    });
  }
  if (!drawPending) { drawPending = true; requestAnimationFrame(() => { drawPending = false; redraw(); }); }
}

ws.onmessage = (ev) => {
  const m = JSON.parse(ev.data);
  if (m.type === 'hello') build(m);
  else if (m.type === 'snapshot') onSnapshot(m);
  else if (m.type === 'reply' && m.op === 'tape_plot') { tapeView.plot = m.plot; drawTape(); }
  else if (m.type === 'reply') {
    window.consoleStats.lastReply = m;
    window.consoleStats.replies.push(m);
    document.getElementById('log').textContent =
      `${m.op}${m.kind ? ' ' + m.kind : ''}: ${m.ok ? 'ok' : 'refused'}${m.reason ? ' (' + m.reason + ')' : ''}${m.ack_ms !== undefined ? `, ${m.ack_ms.toFixed(0)} ms` : ''}`;
  }
};
ws.onclose = () => { const b = document.getElementById('state'); b.textContent = 'disconnected'; b.className = 'state'; };

document.getElementById('btn-take').onclick = () => send('take');
document.getElementById('btn-release').onclick = () => send('release');
for (const kind of ['enable', 'hold', 'reset', 'estop']) {
  document.getElementById(`btn-${kind}`).onclick = () => send('command', { kind });
}
document.getElementById('btn-tape-load').onclick = () => send('tape_load', { path: document.getElementById('tape-path').value });
document.getElementById('tape-file').onchange = (ev) => {
  const f = ev.target.files[0];
  if (!f) return;
  f.text().then((csv) => send('tape_load', { name: f.name, csv }));
};
document.getElementById('btn-tape-prepare').onclick = () => send('tape_prepare', {
  speedup: parseFloat(document.getElementById('tape-speedup').value),
  smooth: document.getElementById('tape-smooth').checked,
  kicks: document.getElementById('tape-kicks').checked,
  loop: document.getElementById('tape-loop').checked,
});
document.getElementById('btn-tape-play').onclick = () => send('tape_play');
document.getElementById('btn-tape-stop').onclick = () => send('tape_stop');
