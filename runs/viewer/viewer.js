// The episode page that `jointly view` writes: the recorded robot in 3D, played back. The episode
// is the JSON in <script id="episode"> (runs/src/view_command.cpp says its form); three.js comes
// from the page's import map, inlined, so the page loads nothing. World frame: z up, x forward.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const episode = JSON.parse(document.getElementById('episode').textContent);
const frameCount = episode.frames.hand.length;
const colours = {
  link: 0x2f6db5, joint: 0x15294a, hand: 0xffc400, target: 0xd7261e, path: 0xe65100, com: 0x8e24aa,
  support: 0x43a047, waypoint: 0x00897b, floor: 0xb0b4ba, background: 0xf4f5f7,
};

// Known per-cycle series, how the panel shows them; any other series is shown under its own key.
const seriesRows = {
  target_distance: ['distance to target', (v) => (1000 * v).toFixed(1) + ' mm'],
  gamma: ['γ', (v) => v.toFixed(3)],
  support_margin: ['support margin D1', (v) => (1000 * v).toFixed(1) + ' mm'],
  com_distance: ['COM to centre', (v) => (1000 * v).toFixed(1) + ' mm'],
  hand_speed: ['hand speed', (v) => v.toFixed(3) + ' m/s'],
  active_waypoint: ['active waypoint', (v) => String(v)],
};

const vec = (p) => new THREE.Vector3(p[0], p[1], p[2]);
const bodyAt = (frame, b) => {
  const flat = episode.frames.bodies[frame];
  return new THREE.Vector3(flat[3 * b], flat[3 * b + 1], flat[3 * b + 2]);
};

// The extent of everything the episode shows, to size the markers and place the camera.
function episodeBounds() {
  const box = new THREE.Box3();
  for (let k = 0; k < frameCount; ++k)
    for (let b = 0; b < episode.bodies.length; ++b) box.expandByPoint(bodyAt(k, b));
  box.expandByPoint(vec(episode.target));
  for (const w of episode.waypoints ?? []) box.expandByPoint(vec(w));
  return box;
}

const canvas = document.getElementById('view');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
} catch (error) {
  document.getElementById('message').textContent = `This page needs WebGL, which this browser does not give it (${error.message}).`;
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(colours.background);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2, -3, 5);
scene.add(sun);

const bounds = episodeBounds();
const size = bounds.getSize(new THREE.Vector3()).length();
const linkRadius = 0.011 * size;
const unlit = (colour, extra = {}) => new THREE.MeshBasicMaterial({ color: colour, ...extra });

function addFloor() {
  const centre = bounds.getCenter(new THREE.Vector3());
  const extent = Math.ceil(2 * Math.max(bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y, 1));
  const grid = new THREE.GridHelper(extent, 10 * extent, colours.floor, 0xd5d8dc);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor is x-y
  grid.position.set(Math.round(centre.x), Math.round(centre.y), 0);
  scene.add(grid);
  const polygon = episode.support_polygon;
  if (polygon.length >= 3) {
    const shape = new THREE.Shape(polygon.map(([x, y]) => new THREE.Vector2(x, y)));
    const fill = new THREE.Mesh(new THREE.ShapeGeometry(shape),
                                unlit(colours.support, { transparent: true, opacity: 0.3, side: THREE.DoubleSide }));
    fill.position.z = 0.001;
    scene.add(fill);
    const outline = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(polygon.map(([x, y]) => new THREE.Vector3(x, y, 0.002))),
                                       new THREE.LineBasicMaterial({ color: colours.support }));
    scene.add(outline);
  }
  if (episode.support_centre) {
    const centreMark = new THREE.Mesh(new THREE.RingGeometry(0.4 * linkRadius, 0.7 * linkRadius, 24), unlit(colours.support));
    centreMark.position.set(episode.support_centre[0], episode.support_centre[1], 0.003);
    scene.add(centreMark);
  }
}

// One capsule per link between a body origin and its parent's (a rigid link keeps its length),
// a sphere per joint; links whose two origins coincide are only their joint.
function makeRobot() {
  const linkMaterial = new THREE.MeshLambertMaterial({ color: colours.link });
  const jointMaterial = new THREE.MeshLambertMaterial({ color: colours.joint });
  const jointGeometry = new THREE.SphereGeometry(1.25 * linkRadius, 16, 12);
  const links = [], joints = [];
  episode.parents.forEach((parent, b) => {
    const joint = new THREE.Mesh(jointGeometry, jointMaterial);
    scene.add(joint);
    joints.push(joint);
    if (parent < 0) return;
    const length = bodyAt(0, b).distanceTo(bodyAt(0, parent));
    if (length < 1e-4) return;
    const link = new THREE.Mesh(new THREE.CapsuleGeometry(linkRadius, length, 4, 12), linkMaterial);
    scene.add(link);
    links.push({ mesh: link, body: b, parent });
  });
  return { links, joints };
}

function makeMarkers() {
  const target = new THREE.Mesh(new THREE.SphereGeometry(2.2 * linkRadius, 24, 16), unlit(colours.target));
  target.position.copy(vec(episode.target));
  scene.add(target);
  // The hand is drawn last and over everything, so that it stays visible at the target, behind
  // links and under the translucent path.
  const hand = new THREE.Mesh(new THREE.SphereGeometry(1.3 * linkRadius, 20, 14),
                              unlit(colours.hand, { depthTest: false, transparent: true }));
  hand.renderOrder = 10;
  scene.add(hand);
  const pathPoints = episode.frames.hand.map(vec);
  const fullPath = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pathPoints),
                                  new THREE.LineBasicMaterial({ color: colours.path, transparent: true, opacity: 0.35 }));
  const travelled = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pathPoints),
                                   new THREE.LineBasicMaterial({ color: colours.path }));
  scene.add(fullPath, travelled);
  const com = new THREE.Mesh(new THREE.SphereGeometry(0.9 * linkRadius, 16, 12), unlit(colours.com));
  const comFloor = new THREE.Mesh(new THREE.CircleGeometry(0.9 * linkRadius, 24), unlit(colours.com));
  const comDrop = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
                                 new THREE.LineDashedMaterial({ color: colours.com, dashSize: 0.02, gapSize: 0.015 }));
  scene.add(com, comFloor, comDrop);
  const waypoints = (episode.waypoints ?? []).map((w) => {
    const mark = new THREE.Mesh(new THREE.SphereGeometry(1.1 * linkRadius, 16, 12), unlit(colours.waypoint));
    mark.position.copy(vec(w));
    scene.add(mark);
    return mark;
  });
  if (waypoints.length > 1) {
    const route = new THREE.Line(new THREE.BufferGeometry().setFromPoints(waypoints.map((m) => m.position)),
                                 new THREE.LineDashedMaterial({ color: colours.waypoint, dashSize: 0.02, gapSize: 0.015 }));
    route.computeLineDistances();
    scene.add(route);
  }
  return { target, hand, travelled, com, comFloor, comDrop, waypoints };
}

addFloor();
const robot = makeRobot();
const markers = makeMarkers();

const camera = new THREE.PerspectiveCamera(40, 1, 0.01 * size, 20 * size);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, canvas);
function resetView() {
  // From the front right and above: HRP-2 faces +x and reaches with its right hand (-y).
  const centre = bounds.getCenter(new THREE.Vector3());
  const distance = (0.55 * size) / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));  // the bounds' sphere fits
  camera.position.copy(centre).add(new THREE.Vector3(1, -0.9, 0.35).normalize().multiplyScalar(distance));
  centre.z -= 0.06 * size;  // a little room under the floor for the controls
  controls.target.copy(centre);
  controls.update();
}
resetView();

const yAxis = new THREE.Vector3(0, 1, 0);
function pose(frame) {
  robot.joints.forEach((joint, b) => joint.position.copy(bodyAt(frame, b)));
  for (const { mesh, body, parent } of robot.links) {
    const from = bodyAt(frame, parent), to = bodyAt(frame, body);
    mesh.position.copy(from).add(to).multiplyScalar(0.5);
    mesh.quaternion.setFromUnitVectors(yAxis, to.sub(from).normalize());
  }
  markers.hand.position.copy(vec(episode.frames.hand[frame]));
  markers.travelled.geometry.setDrawRange(0, frame + 1);
  const com = vec(episode.frames.com[frame]);
  markers.com.position.copy(com);
  markers.comFloor.position.set(com.x, com.y, 0.003);
  markers.comDrop.geometry.setFromPoints([com, new THREE.Vector3(com.x, com.y, 0)]);
  markers.comDrop.computeLineDistances();
  const active = episode.series.active_waypoint?.[frame];
  markers.waypoints.forEach((mark, k) => mark.scale.setScalar(k === active ? 1.6 : 1));
}

// The panel: what the episode is, then the cycle's readings.
const readout = document.getElementById('readout');
function row(label) {
  const tr = readout.insertRow();
  tr.insertCell().textContent = label;
  const value = tr.insertCell();
  value.className = 'value';
  return value;
}
document.getElementById('title').textContent = `${episode.robot}: ${episode.source}`;
document.title = `jointly: ${episode.source}`;
row('outcome').textContent = `${episode.outcome} after ${episode.cycles} cycles`;
const cycleCell = row('cycle'), timeCell = row('time');
// Without a support polygon (a fixed-base arm) there is no balance to show.
const hasSupport = episode.support_polygon.length >= 3;
if (!hasSupport) for (const key of ['support_margin', 'com_distance']) delete episode.series[key];
const rank = (key) => (key in seriesRows ? Object.keys(seriesRows).indexOf(key) : Infinity);
const seriesKeys = Object.keys(episode.series).sort((a, b) => rank(a) - rank(b) || a.localeCompare(b));
const seriesCells = seriesKeys.map((key) => {
  const [label, format] = seriesRows[key] ?? [key, (v) => String(+v.toPrecision(4))];
  return { cell: row(label), values: episode.series[key], format };
});
document.getElementById('legend').innerHTML = [
  ['robot', colours.link], ['hand', colours.hand], ['hand path', colours.path], ['target', colours.target],
  ...(hasSupport ? [['support polygon', colours.support]] : []), ['COM and its floor projection', colours.com],
  ...(markers.waypoints.length ? [['waypoints', colours.waypoint]] : []),
].map(([label, c]) => `<span class="swatch" style="background:#${c.toString(16).padStart(6, '0')}"></span>${label}`).join('<br>');

function showReadings(frame) {
  cycleCell.textContent = `${frame} / ${frameCount - 1}`;
  timeCell.textContent = (frame * episode.period).toFixed(3) + ' s';
  for (const { cell, values, format } of seriesCells) cell.textContent = format(values[frame]);
}

// Playback: the episode's own time, scaled by the speed; the slider is the current cycle.
const slider = document.getElementById('slider'), playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
slider.max = String(frameCount - 1);
let frame = 0, playing = false, playTime = 0, lastTick = null;

function render() {
  renderer.render(scene, camera);
}
function showFrame(k) {
  frame = Math.max(0, Math.min(frameCount - 1, Math.round(k)));
  slider.value = String(frame);
  pose(frame);
  showReadings(frame);
  render();
}
function setFrame(k) {
  showFrame(k);
  playTime = frame * episode.period;
}
function setPlaying(on) {
  if (on && frame === frameCount - 1) setFrame(0);
  playing = on;
  lastTick = null;
  playButton.textContent = on ? 'pause' : 'play';
}
playButton.addEventListener('click', () => setPlaying(!playing));
slider.addEventListener('input', () => setFrame(Number(slider.value)));
document.getElementById('reset').addEventListener('click', () => { resetView(); render(); });
window.addEventListener('keydown', (e) => {
  if (e.key === ' ' && e.target === document.body) { e.preventDefault(); setPlaying(!playing); }
});

function resize() {
  renderer.setSize(window.innerWidth, window.innerHeight, false);
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  render();
}
window.addEventListener('resize', resize);
controls.addEventListener('change', render);

function tick(now) {
  if (playing) {
    if (lastTick !== null) playTime += ((now - lastTick) / 1000) * Number(speedSelect.value);
    lastTick = now;
    const k = Math.floor(playTime / episode.period);
    if (k >= frameCount - 1) setPlaying(false);
    showFrame(k);
  }
  requestAnimationFrame(tick);
}

resize();
setFrame(0);
requestAnimationFrame(tick);

// For tests and the console: the camera, a world point's position on the page (CSS pixels), and
// the current frame.
window.jointlyViewer = {
  camera, renderer, scene, episode, frameCount, setFrame, setPlaying,
  get frame() { return frame; },
  get playing() { return playing; },
  handPosition: () => markers.hand.position.toArray(),
  project(point) {
    const p = vec(point).project(camera);
    const rect = canvas.getBoundingClientRect();
    return [rect.left + ((p.x + 1) / 2) * rect.width, rect.top + ((1 - p.y) / 2) * rect.height];
  },
  ready: true,
  readyAt: performance.now(),  // ms since the page's navigation started
};
