// report.html's 3D replay of a run: the arena, the vehicles coloured by task with a ring in their
// own colour, the target drone, its ball and tether, the balloons until they burst, the fitted
// figure-eights. A time slider, play and pause at 1x to 20x, a view that follows a chosen
// vehicle, that vehicle's camera (its gimbal camera's view drawn from the record, and the frame
// recorded nearest before the moment where the run had cameras), and a timeline of every
// vehicle's tasks and of the events under the slider; clicking an event jumps there.
// The record is the JSON of app/replay.h in #replay-data. tests/report/replay_browser_test.sh
// opens a report in headless Chromium through window.replay (below).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const D = JSON.parse(document.getElementById('replay-data').textContent);
const $ = (id) => document.getElementById(id);
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // W is ENU: z up

const kTrailS = 15;        // [s] of track drawn behind each vehicle
const kVehicleBox = [1.0, 1.0, 0.3];
const kTargetBox = [0.8, 0.8, 0.3];
const kBallShown = 0.4;    // [m] radius drawn: the 0.1 m ball would be a pixel
const kShownScale = 2.5;   // the vehicles and the target drawn larger than they are, to be seen
const kDeadColor = 0x333333;

// ---- sampling the record --------------------------------------------------------------------
// The last sample at or before t (the first before the track starts).
function indexAt(ts, t) {
  let lo = 0, hi = ts.length - 1;
  if (hi < 0 || t <= ts[0]) return 0;
  if (t >= ts[hi]) return hi;
  while (hi - lo > 1) {
    const m = (lo + hi) >> 1;
    if (ts[m] <= t) lo = m; else hi = m;
  }
  return lo;
}
// Position at t, linearly between samples; returns the sample index before t.
function positionAt(track, t, out) {
  const ts = track.t, p = track.p;
  const i = indexAt(ts, t), j = Math.min(i + 1, ts.length - 1);
  const a = j > i && ts[j] > ts[i] ? Math.min(1, Math.max(0, (t - ts[i]) / (ts[j] - ts[i]))) : 0;
  out.set(p[3 * i] + (p[3 * j] - p[3 * i]) * a, p[3 * i + 1] + (p[3 * j + 1] - p[3 * i + 1]) * a,
          p[3 * i + 2] + (p[3 * j + 2] - p[3 * i + 2]) * a);
  return i;
}
function taskAt(v, t) {
  if (v.dead_t !== null && t >= v.dead_t) return null;
  return v.task[indexAt(v.t, t)];
}

// ---- the scene ------------------------------------------------------------------------------
const canvas = $('replay-3d');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe6ec);
scene.add(new THREE.HemisphereLight(0xffffff, 0x887766, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(-40, -60, 80);
scene.add(sun);

const A = D.arena;
const arena = new THREE.Group();
arena.position.set(A.center[0], A.center[1], A.center[2]);
arena.rotation.z = A.yaw;
scene.add(arena);
{
  const [L, W, H] = A.size;
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(L * 1.6, W * 1.6),
                                new THREE.MeshLambertMaterial({ color: 0xd9cba3 }));
  arena.add(ground);
  const grid = new THREE.GridHelper(Math.max(L, W) * 1.6, Math.round(Math.max(L, W) * 1.6 / 10), 0xb8a983, 0xc9bb93);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = 0.01;
  arena.add(grid);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(L, W, H)),
                                       new THREE.LineBasicMaterial({ color: 0x444444 }));
  edges.position.z = H / 2;
  arena.add(edges);
  const netMaterial = new THREE.MeshBasicMaterial({ color: 0x555555, transparent: true, opacity: 0.08,
                                                    side: THREE.DoubleSide, depthWrite: false });
  for (const s of [-1, 1]) {
    const nx = new THREE.Mesh(new THREE.PlaneGeometry(W, H), netMaterial);
    nx.rotation.set(Math.PI / 2, Math.PI / 2, 0);
    nx.position.set(s * L / 2, 0, H / 2);
    arena.add(nx);
    const ny = new THREE.Mesh(new THREE.PlaneGeometry(L, H), netMaterial);
    ny.rotation.x = Math.PI / 2;
    ny.position.set(0, s * W / 2, H / 2);
    arena.add(ny);
  }
}
{
  const z = D.arena.zone;
  const zone = new THREE.Mesh(new THREE.BoxGeometry(z.size[0], z.size[1], 0.04),
                              new THREE.MeshLambertMaterial({ color: 0x2e9e6e, transparent: true, opacity: 0.6 }));
  zone.position.set(z.center[0], z.center[1], 0.03);
  zone.rotation.z = A.yaw;
  scene.add(zone);
}

const balloons = D.balloons.items.map((b) => {
  const g = new THREE.Group();
  const r = D.balloons.diameter / 2;
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14),
                                new THREE.MeshLambertMaterial({ color: D.colors.balloon }));
  sphere.position.set(b.p[0], b.p[1], b.p[2]);
  const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, b.p[2] - r, 6),
                              new THREE.MeshLambertMaterial({ color: 0x666666 }));
  pole.rotation.x = Math.PI / 2;
  pole.position.set(b.p[0], b.p[1], (b.p[2] - r) / 2);
  g.add(pole);
  g.add(sphere);
  scene.add(g);
  return { item: b, sphere };
});

function label(text, color) {
  const c = document.createElement('canvas');
  c.width = 256, c.height = 64;
  const g = c.getContext('2d');
  g.font = 'bold 36px sans-serif';
  g.fillStyle = 'rgba(255,255,255,0.85)';
  g.fillRect(0, 8, 18 + g.measureText(text).width, 48);
  g.fillStyle = color;
  g.fillText(text, 8, 45);
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
  s.scale.set(4, 1, 1);
  s.center.set(0, 0);
  return s;
}

const taskColors = D.tasks.map((k) => new THREE.Color(k.color));
const vehicles = D.vehicles.map((v) => {
  const g = new THREE.Group();
  const body = new THREE.Mesh(new THREE.BoxGeometry(...kVehicleBox), new THREE.MeshLambertMaterial());
  g.add(body);
  const ring = new THREE.Mesh(new THREE.TorusGeometry(0.9, 0.12, 8, 32),
                              new THREE.MeshLambertMaterial({ color: v.color }));
  g.add(ring);
  const nose = new THREE.Mesh(new THREE.ConeGeometry(0.25, 0.8, 12), new THREE.MeshLambertMaterial({ color: v.color }));
  nose.rotation.z = -Math.PI / 2;
  nose.position.x = 0.9;
  g.add(nose);
  const tag = label(v.id, v.color);
  tag.position.set(0.6, 0, 0.8);
  g.add(tag);
  g.scale.setScalar(kShownScale);
  scene.add(g);
  const stalk = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
                               new THREE.LineBasicMaterial({ color: v.color, transparent: true, opacity: 0.5 }));
  scene.add(stalk);
  const trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: v.color }));
  scene.add(trail);
  return { v, g, body, stalk, trail };
});

const target = D.target && (() => {
  const m = new THREE.Mesh(new THREE.BoxGeometry(...kTargetBox), new THREE.MeshLambertMaterial({ color: 0x404040 }));
  m.scale.setScalar(kShownScale);
  scene.add(m);
  return m;
})();
const ball = D.ball && (() => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(kBallShown, 16, 12),
                           new THREE.MeshLambertMaterial({ color: D.colors.ball }));
  scene.add(m);
  return m;
})();
const tether = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
                              new THREE.LineBasicMaterial({ color: 0x111111 }));
scene.add(tether);
for (const f of D.fits) {
  const v = D.vehicles.find((x) => x.id === f.uav);
  const pts = [];
  for (let i = 0; i + 2 < f.p.length; i += 3) pts.push(new THREE.Vector3(f.p[i], f.p[i + 1], f.p[i + 2]));
  const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                              new THREE.LineDashedMaterial({ color: v ? v.color : 0x000000, dashSize: 1, gapSize: 0.6 }));
  line.computeLineDistances();
  scene.add(line);
}

// ---- cameras: the overview (orbit, or following a vehicle) and the chosen vehicle's camera ----
const view = new THREE.PerspectiveCamera(45, 1, 0.5, 2000);
{
  const [L, W] = A.size, d = Math.max(L, W);
  view.position.set(A.center[0] + 0.35 * d, A.center[1] - 0.95 * d, 0.55 * d);
}
const controls = new OrbitControls(view, canvas);
controls.target.set(A.center[0], A.center[1], 3);
controls.update();
const onboard = new THREE.PerspectiveCamera(60, 4 / 3, 0.3, 500);
const camCanvas = $('replay-camera');
const camRenderer = new THREE.WebGLRenderer({ canvas: camCanvas, antialias: true, preserveDrawingBuffer: true });
camRenderer.setPixelRatio(1);

// ---- state and drawing ------------------------------------------------------------------------
const slider = $('replay-time');
const state = { t: 0, playing: false, speed: 1, follow: '', camera: D.vehicles.length ? D.vehicles[0].id : '',
                trails: true, lens: 'hand' };
const tmp = new THREE.Vector3(), tmp2 = new THREE.Vector3();
let followLast = null;

function placeVehicles(t) {
  for (const o of vehicles) {
    const v = o.v;
    const i = positionAt(v, t, tmp);
    o.g.position.copy(tmp);
    o.g.rotation.z = v.yaw[i];
    const task = taskAt(v, t);
    o.body.material.color.set(task === null ? kDeadColor : taskColors[task]);
    o.stalk.geometry.setFromPoints([new THREE.Vector3(tmp.x, tmp.y, 0), tmp.clone()]);
    o.trail.visible = state.trails;
    if (state.trails) {
      const pts = [];
      for (let k = indexAt(v.t, t - kTrailS); k < v.t.length && v.t[k] <= t; ++k)
        pts.push(new THREE.Vector3(v.p[3 * k], v.p[3 * k + 1], v.p[3 * k + 2]));
      pts.push(tmp.clone());
      o.trail.geometry.dispose();
      o.trail.geometry = new THREE.BufferGeometry().setFromPoints(pts);
    }
  }
}

function placeTargets(t) {
  if (target) positionAt(D.target, t, tmp), target.position.copy(tmp);
  if (ball) positionAt(D.ball, t, tmp2), ball.position.copy(tmp2);
  const attached = target && ball && tmp.distanceTo(tmp2) < D.tether_m + 0.5;
  tether.visible = !!attached;
  if (attached) tether.geometry.setFromPoints([tmp.clone(), tmp2.clone()]);
  for (const b of balloons) b.sphere.visible = b.item.burst_t === null || t < b.item.burst_t;
}

function followChosen() {
  const o = vehicles.find((x) => x.v.id === state.follow);
  if (!o) { followLast = null; return; }
  const p = o.g.position;
  if (followLast) {
    view.position.add(tmp.copy(p).sub(followLast));
  } else {
    view.position.set(p.x - 12, p.y - 18, p.z + 12);
  }
  controls.target.copy(p);
  followLast = p.clone();
  controls.update();
}

// The chosen vehicle's chosen camera: at the vehicle, along its yaw, tilted down, level (the
// hand camera looks along the arm, the gimbal's is stabilised, the down camera looks down).
function placeOnboard() {
  const o = vehicles.find((x) => x.v.id === state.camera);
  const c = D.cameras[state.lens];
  if (!o || !c) return;
  onboard.aspect = c.aspect;
  onboard.fov = THREE.MathUtils.radToDeg(2 * Math.atan(Math.tan(c.hfov / 2) / c.aspect));
  onboard.updateProjectionMatrix();
  onboard.position.copy(o.g.position);
  const yaw = o.g.rotation.z;
  const forward = new THREE.Vector3(Math.cos(yaw), Math.sin(yaw), 0);
  const dir = forward.clone().multiplyScalar(Math.cos(c.tilt_down)).add(new THREE.Vector3(0, 0, -Math.sin(c.tilt_down)));
  // Looking straight down, "up" in the picture is the vehicle's heading.
  onboard.up.copy(Math.abs(dir.z) > 0.99 ? forward : new THREE.Vector3(0, 0, 1));
  onboard.lookAt(tmp.copy(o.g.position).add(dir));
  o.g.visible = false;  // not its own airframe in its view
  camRenderer.render(scene, onboard);
  o.g.visible = true;
}

function showStill(t) {
  const img = $('replay-still'), note = $('replay-still-note');
  let best = null;
  for (const s of D.stills)
    if (s.uav === state.camera && s.camera === state.lens && s.t <= t + 1e-6 && (!best || s.t >= best.t)) best = s;
  if (!D.stills.length) {
    img.hidden = true;
    note.textContent = 'This run had no cameras: the view beside is drawn from the record.';
  } else if (best) {
    if (img.dataset.t !== String(best.t) || img.dataset.uav !== best.uav) {
      img.src = best.src, img.dataset.t = String(best.t), img.dataset.uav = best.uav;
    }
    img.hidden = false;
    note.textContent = `${best.uav} ${best.camera} camera, frame of ${best.t.toFixed(1)} s`;
  } else {
    img.hidden = true;
    note.textContent = `no ${state.lens} frame of ${state.camera} recorded before ${t.toFixed(1)} s`;
  }
}

function sizeCanvases() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) {
    renderer.setSize(w, h, false);
    view.aspect = w / h;
    view.updateProjectionMatrix();
  }
  if (camCanvas.width !== camCanvas.clientWidth || camCanvas.height !== camCanvas.clientHeight)
    camRenderer.setSize(camCanvas.clientWidth, camCanvas.clientHeight, false);
}

function draw() {
  sizeCanvases();
  const t = state.t;
  placeVehicles(t);
  placeTargets(t);
  followChosen();
  renderer.render(scene, view);
  placeOnboard();
  showStill(t);
  drawTimeline();
  $('replay-clock').textContent = `${t.toFixed(1)} s of ${D.end_s.toFixed(1)} s`;
  slider.value = String(t);
}

// ---- the timeline: each vehicle's tasks by colour, the events above them ----------------------
const tl = $('replay-timeline');
const kRow = 16, kEventBand = 22, kLeft = 60;
function tlX(t, w) { return kLeft + (w - kLeft - 8) * (t / Math.max(D.end_s, 1e-9)); }
function drawTimeline() {
  const w = tl.clientWidth, h = kEventBand + kRow * D.vehicles.length + 6;
  if (tl.width !== w || tl.height !== h) tl.width = w, tl.height = h;
  tl.style.height = `${h}px`;
  const g = tl.getContext('2d');
  g.clearRect(0, 0, w, h);
  g.font = '12px sans-serif';
  D.vehicles.forEach((v, r) => {
    const y = kEventBand + r * kRow;
    g.fillStyle = v.color;
    g.fillText(v.id, 4, y + 12);
    const end = v.dead_t === null ? D.end_s : v.dead_t;
    for (let i = 0; i < v.t.length && v.t[i] < end; ++i) {
      const t1 = Math.min(i + 1 < v.t.length ? v.t[i + 1] : end, end);
      g.fillStyle = D.tasks[v.task[i]].color;
      g.fillRect(tlX(v.t[i], w), y + 2, Math.max(1, tlX(t1, w) - tlX(v.t[i], w) + 0.5), kRow - 4);
    }
    if (v.dead_t !== null) {
      g.fillStyle = '#000';
      g.fillText('\u2715', tlX(v.dead_t, w) + 2, y + 12);
    }
  });
  for (const e of D.events) {
    const x = tlX(e.t, w);
    const big = e.mark !== 'none';
    g.fillStyle = e.color;
    g.beginPath();
    g.moveTo(x, big ? 4 : 12);
    g.lineTo(x - (big ? 5 : 2.5), big ? 16 : 18);
    g.lineTo(x + (big ? 5 : 2.5), big ? 16 : 18);
    g.fill();
  }
  g.strokeStyle = '#000';
  g.beginPath();
  g.moveTo(tlX(state.t, w) + 0.5, 0);
  g.lineTo(tlX(state.t, w) + 0.5, h);
  g.stroke();
}
// A click on an event's mark jumps to it; anywhere else on the timeline, to that time.
tl.addEventListener('click', (ev) => {
  const r = tl.getBoundingClientRect(), x = ev.clientX - r.left, y = ev.clientY - r.top, w = tl.clientWidth;
  let best = null;
  if (y < kEventBand)
    for (const e of D.events) {
      const d = Math.abs(tlX(e.t, w) - x);
      if (d <= 6 && (!best || d < best.d || (d === best.d && e.mark !== 'none'))) best = { d, e };
    }
  const t = best ? best.e.t : ((x - kLeft) / (w - kLeft - 8)) * D.end_s;
  setTime(t);
  if (best) $('replay-event').textContent = `${best.e.t.toFixed(2)} s ${best.e.uav} ${best.e.text}`;
});
tl.addEventListener('mousemove', (ev) => {
  const r = tl.getBoundingClientRect(), x = ev.clientX - r.left, w = tl.clientWidth;
  const near = ev.clientY - r.top < kEventBand && D.events.find((e) => Math.abs(tlX(e.t, w) - x) <= 6);
  tl.title = near ? `${near.t.toFixed(2)} s ${near.uav} ${near.text}` : '';
});

// ---- controls ---------------------------------------------------------------------------------
function setTime(t) {
  state.t = Math.min(Math.max(t, 0), D.end_s);
  draw();
}
slider.max = String(D.end_s);
slider.step = '0.05';
slider.addEventListener('input', () => { state.playing = false; updatePlay(); setTime(Number(slider.value)); });
function updatePlay() { $('replay-play').textContent = state.playing ? 'pause' : 'play'; }
$('replay-play').addEventListener('click', () => {
  if (!state.playing && state.t >= D.end_s) state.t = 0;
  state.playing = !state.playing;
  updatePlay();
});
$('replay-speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
$('replay-trails').addEventListener('change', (e) => { state.trails = e.target.checked; draw(); });
for (const sel of [$('replay-follow'), $('replay-camera-of')])
  for (const v of D.vehicles) sel.add(new Option(v.id, v.id));
$('replay-camera-of').value = state.camera;
// The cameras to look through: those with recorded frames first, the most recorded first.
{
  const count = (l) => D.stills.filter((s) => s.camera === l).length;
  const order = ['hand', 'gimbal', 'down'];
  const lenses = Object.keys(D.cameras).sort((a, b) => count(b) - count(a) || order.indexOf(a) - order.indexOf(b));
  const sel = $('replay-lens');
  for (const l of lenses) sel.add(new Option(`${l} camera`, l));
  state.lens = lenses[0];
  sel.addEventListener('change', (e) => { state.lens = e.target.value; draw(); });
}
$('replay-follow').addEventListener('change', (e) => { state.follow = e.target.value; followLast = null; draw(); });
$('replay-camera-of').addEventListener('change', (e) => { state.camera = e.target.value; draw(); });
for (const b of document.querySelectorAll('[data-jump]'))
  b.addEventListener('click', () => { setTime(Number(b.dataset.jump)); canvas.scrollIntoView({ block: 'center' }); });
controls.addEventListener('change', () => { if (!state.playing) renderer.render(scene, view); });

let last = null;
function tick(now) {
  if (state.playing && last !== null) {
    state.t += ((now - last) / 1000) * state.speed;
    if (state.t >= D.end_s) state.t = D.end_s, state.playing = false, updatePlay();
    draw();
  }
  last = now;
  requestAnimationFrame(tick);
}
setTime(0);
requestAnimationFrame(tick);

// For tests and for people at the console: where each moving thing is drawn at time t, in CSS
// pixels of the 3D view (the vehicles, the target, the ball), and the time shown.
window.replay = {
  ready: true,
  time: () => state.t,
  setTime,
  project(t) {
    const out = [];
    const put = (id, p) => {
      const q = p.clone().project(view);
      out.push({ id, x: (q.x + 1) / 2 * canvas.clientWidth, y: (1 - q.y) / 2 * canvas.clientHeight });
    };
    for (const v of D.vehicles) positionAt(v, t, tmp), put(v.id, tmp);
    if (D.target) positionAt(D.target, t, tmp), put('target', tmp);
    if (D.ball) positionAt(D.ball, t, tmp), put('ball', tmp);
    return out;
  },
  events: () => D.events,
  timelineX: (t) => tlX(t, tl.clientWidth),
  balloonBurstsBetween: (t0, t1) => D.balloons.items.filter((b) => b.burst_t !== null && b.burst_t > t0 && b.burst_t <= t1).length,
};
