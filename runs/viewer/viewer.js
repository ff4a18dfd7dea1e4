// The episode page that `jointly view` writes: recorded robots in 3D, played back. The episodes
// are the JSON in <script id="episodes"> (runs/src/view_command.cpp says its form); several are
// overlaid on one time line, each robot in its own tint. three.js comes from the page's import
// map, inlined, so the page loads nothing. World frame: z up, x forward.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const { episodes } = JSON.parse(document.getElementById('episodes').textContent);
// Frame k of an episode is its recorded cycle frames.cycle[k]: every cycle, or for a long episode
// an even sample of them. The time line is in cycles; each is shown by an episode's last frame at
// or before it.
const lastCycle = (episode) => episode.frames.cycle[episode.frames.cycle.length - 1];
const frameCount = Math.max(...episodes.map((e) => lastCycle(e) + 1));
const colours = {
  joint: 0x15294a, hand: 0xffc400, target: 0xd7261e, path: 0xe65100, com: 0x8e24aa,
  support: 0x43a047, waypoint: 0x00897b, floor: 0xb0b4ba, background: 0xf4f5f7,
};
// Robot tints, one per episode: the first is the blue the browser test looks for.
const tints = [0x2f6db5, 0x7a7f87, 0x2a9d8f, 0xb5651d, 0x6a4c93];
const tint = (k) => tints[k % tints.length];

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
const bodyAt = (episode, frame, b) => {
  const flat = episode.frames.bodies[frame];
  return new THREE.Vector3(flat[3 * b], flat[3 * b + 1], flat[3 * b + 2]);
};
// The frame an episode shows at cycle `cycle` of the time line: the last at or before it (an
// episode shorter than the time line holds its last frame).
const frameOf = (episode, cycle) => {
  const cycles = episode.frames.cycle;
  let low = 0, high = cycles.length - 1;
  while (low < high) {
    const middle = Math.ceil((low + high) / 2);
    if (cycles[middle] <= cycle) low = middle;
    else high = middle - 1;
  }
  return low;
};
const sampled = (episode) => episode.frames.cycle.length < episode.records;
const hasSupport = (episode) => episode.support_polygon.length >= 3;
const distinct = (items, key) => [...new Map(items.map((item) => [JSON.stringify(key(item)), item])).values()];

// The extent of everything the episodes show, to size the markers and place the camera.
function episodeBounds() {
  const box = new THREE.Box3();
  for (const e of episodes) {
    for (let k = 0; k < e.frames.hand.length; ++k)
      for (let b = 0; b < e.bodies.length; ++b) box.expandByPoint(bodyAt(e, k, b));
    box.expandByPoint(vec(e.target));
    for (const w of e.waypoints ?? []) box.expandByPoint(vec(w));
  }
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
const line = (points, material) => new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), material);
const dashed = (colour) => new THREE.LineDashedMaterial({ color: colour, dashSize: 0.02, gapSize: 0.015 });

// The floor grid, and each distinct support polygon with its centre.
function addFloor() {
  const centre = bounds.getCenter(new THREE.Vector3());
  const extent = Math.ceil(2 * Math.max(bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y, 1));
  const grid = new THREE.GridHelper(extent, 10 * extent, colours.floor, 0xd5d8dc);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor is x-y
  grid.position.set(Math.round(centre.x), Math.round(centre.y), 0);
  scene.add(grid);
  for (const e of distinct(episodes.filter(hasSupport), (e) => [e.support_polygon, e.support_centre])) {
    const polygon = e.support_polygon;
    const shape = new THREE.Shape(polygon.map(([x, y]) => new THREE.Vector2(x, y)));
    const fill = new THREE.Mesh(new THREE.ShapeGeometry(shape),
                                unlit(colours.support, { transparent: true, opacity: 0.3, side: THREE.DoubleSide }));
    fill.position.z = 0.001;
    const outline = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(polygon.map(([x, y]) => new THREE.Vector3(x, y, 0.002))),
                                       new THREE.LineBasicMaterial({ color: colours.support }));
    scene.add(fill, outline);
    if (e.support_centre) {
      const centreMark = new THREE.Mesh(new THREE.RingGeometry(0.4 * linkRadius, 0.7 * linkRadius, 24), unlit(colours.support));
      centreMark.position.set(e.support_centre[0], e.support_centre[1], 0.003);
      scene.add(centreMark);
    }
  }
}

// Each distinct target and waypoint route.
function addTasks() {
  for (const target of distinct(episodes.map((e) => e.target), (t) => t)) {
    const mark = new THREE.Mesh(new THREE.SphereGeometry(2.2 * linkRadius, 24, 16), unlit(colours.target));
    mark.position.copy(vec(target));
    scene.add(mark);
  }
  const routes = distinct(episodes.map((e) => e.waypoints ?? []).filter((w) => w.length), (w) => w);
  return routes.map((route) => {
    const marks = route.map((w) => {
      const mark = new THREE.Mesh(new THREE.SphereGeometry(1.1 * linkRadius, 16, 12), unlit(colours.waypoint));
      mark.position.copy(vec(w));
      scene.add(mark);
      return mark;
    });
    if (marks.length > 1) scene.add(line(marks.map((m) => m.position), dashed(colours.waypoint)).computeLineDistances());
    return { route: JSON.stringify(route), marks };
  });
}

// One capsule per link between a body origin and its parent's (a rigid link keeps its length),
// a sphere per joint; links whose two origins coincide are only their joint. Episodes after the
// first are translucent, so that the first stays readable under them.
function makeRobot(episode, k) {
  const look = k === 0 ? {} : { transparent: true, opacity: 0.55 };
  const linkMaterial = new THREE.MeshLambertMaterial({ color: tint(k), ...look });
  const jointMaterial = new THREE.MeshLambertMaterial({ color: k === 0 ? colours.joint : tint(k), ...look });
  const jointGeometry = new THREE.SphereGeometry(1.25 * linkRadius, 16, 12);
  const links = [], joints = [];
  episode.parents.forEach((parent, b) => {
    const joint = new THREE.Mesh(jointGeometry, jointMaterial);
    scene.add(joint);
    joints.push(joint);
    if (parent < 0) return;
    const length = bodyAt(episode, 0, b).distanceTo(bodyAt(episode, 0, parent));
    if (length < 1e-4) return;
    const link = new THREE.Mesh(new THREE.CapsuleGeometry(linkRadius, length, 4, 12), linkMaterial);
    scene.add(link);
    links.push({ mesh: link, body: b, parent });
  });
  return { links, joints };
}

// The hand, its path (all of it faint, the part travelled so far strong) and the COM.
function makeMarkers(episode, k) {
  // The hand is drawn last and over everything, so that it stays visible at the target, behind
  // links and under the translucent path.
  const hand = new THREE.Mesh(new THREE.SphereGeometry(1.3 * linkRadius, 20, 14),
                              unlit(colours.hand, { depthTest: false, transparent: true }));
  hand.renderOrder = 10;
  const pathColour = k === 0 ? colours.path : tint(k);
  const pathPoints = episode.frames.hand.map(vec);
  const travelled = line(pathPoints, new THREE.LineBasicMaterial({ color: pathColour }));
  const com = new THREE.Mesh(new THREE.SphereGeometry(0.9 * linkRadius, 16, 12), unlit(colours.com));
  const comFloor = new THREE.Mesh(new THREE.CircleGeometry(0.9 * linkRadius, 24), unlit(colours.com));
  const comDrop = line([new THREE.Vector3(), new THREE.Vector3()], dashed(colours.com));
  scene.add(hand, line(pathPoints, new THREE.LineBasicMaterial({ color: pathColour, transparent: true, opacity: 0.35 })),
            travelled, com, comFloor, comDrop);
  return { hand, travelled, com, comFloor, comDrop };
}

addFloor();
const routes = addTasks();
const shown = episodes.map((episode, k) => ({ episode, robot: makeRobot(episode, k), markers: makeMarkers(episode, k) }));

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
function pose({ episode, robot, markers }, frame) {
  const k = frameOf(episode, frame);
  robot.joints.forEach((joint, b) => joint.position.copy(bodyAt(episode, k, b)));
  for (const { mesh, body, parent } of robot.links) {
    const from = bodyAt(episode, k, parent), to = bodyAt(episode, k, body);
    mesh.position.copy(from).add(to).multiplyScalar(0.5);
    mesh.quaternion.setFromUnitVectors(yAxis, to.sub(from).normalize());
  }
  markers.hand.position.copy(vec(episode.frames.hand[k]));
  markers.travelled.geometry.setDrawRange(0, k + 1);
  const com = vec(episode.frames.com[k]);
  markers.com.position.copy(com);
  markers.comFloor.position.set(com.x, com.y, 0.003);
  markers.comDrop.geometry.setFromPoints([com, new THREE.Vector3(com.x, com.y, 0)]);
  markers.comDrop.computeLineDistances();
}
// The waypoint an episode aims at is drawn larger (the first episode's, where they share a route).
function showActiveWaypoints(frame) {
  for (const { route, marks } of routes) {
    const episode = episodes.find((e) => JSON.stringify(e.waypoints ?? []) === route);
    const active = episode.series.active_waypoint?.[frameOf(episode, frame)];
    marks.forEach((mark, k) => mark.scale.setScalar(k === active ? 1.6 : 1));
  }
}

// The panel: what each episode is, then the cycle's readings, one column per episode.
const readout = document.getElementById('readout');
function row(label) {
  const tr = readout.insertRow();
  tr.insertCell().textContent = label;
  return episodes.map(() => {
    const value = tr.insertCell();
    value.className = 'value';
    return value;
  });
}
const sources = episodes.map((e) => e.source).join(', ');
document.getElementById('title').textContent = `${[...new Set(episodes.map((e) => e.robot))].join(', ')}: ${episodes.length > 1 ? episodes.length + ' episodes' : sources}`;
document.title = `jointly: ${sources}`;
if (episodes.length > 1) row('episode').forEach((cell, k) => {
  cell.textContent = episodes[k].source;
  cell.style.color = `#${tint(k).toString(16).padStart(6, '0')}`;
});
row('outcome').forEach((cell, k) => { cell.textContent = `${episodes[k].outcome} after ${episodes[k].cycles} cycles`; });
if (episodes.some(sampled)) row('frames').forEach((cell, k) => {
  const e = episodes[k];
  cell.textContent = sampled(e) ? `${e.frames.cycle.length} of ${e.records} cycles, evenly spaced` : 'every cycle';
});
const cycleCells = row('cycle'), timeCells = row('time');
// Without a support polygon (a fixed-base arm) there is no balance to show.
for (const e of episodes) if (!hasSupport(e)) for (const key of ['support_margin', 'com_distance']) delete e.series[key];
const rank = (key) => (key in seriesRows ? Object.keys(seriesRows).indexOf(key) : Infinity);
const seriesKeys = [...new Set(episodes.flatMap((e) => Object.keys(e.series)))].sort((a, b) => rank(a) - rank(b) || a.localeCompare(b));
const seriesCells = seriesKeys.map((key) => {
  const [label, format] = seriesRows[key] ?? [key, (v) => String(+v.toPrecision(4))];
  return { key, cells: row(label), format };
});
const swatch = (c) => `<span class="swatch" style="background:#${c.toString(16).padStart(6, '0')}"></span>`;
document.getElementById('legend').innerHTML = [
  ...episodes.map((e, k) => [episodes.length > 1 ? `robot: ${e.source}` : 'robot', tint(k)]),
  ['hand', colours.hand], ['hand path', colours.path], ['target', colours.target],
  ...(episodes.some(hasSupport) ? [['support polygon', colours.support]] : []), ['COM and its floor projection', colours.com],
  ...(routes.length ? [['waypoints', colours.waypoint]] : []),
].map(([label, c]) => `${swatch(c)}${label.replace(/[&<>]/g, (ch) => `&#${ch.charCodeAt(0)};`)}`).join('<br>');

function showReadings(frame) {
  episodes.forEach((e, n) => {
    const k = frameOf(e, frame), cycle = e.frames.cycle[k];
    cycleCells[n].textContent = `${cycle} / ${lastCycle(e)}`;
    timeCells[n].textContent = (cycle * e.period).toFixed(3) + ' s';
    for (const { key, cells, format } of seriesCells) cells[n].textContent = key in e.series ? format(e.series[key][k]) : '';
  });
}

// Playback: the first episode's time, scaled by the speed; the slider is the current cycle.
const period = episodes[0].period;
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
  for (const s of shown) pose(s, frame);
  showActiveWaypoints(frame);
  showReadings(frame);
  render();
}
function setFrame(k) {
  showFrame(k);
  playTime = frame * period;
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
  const width = window.innerWidth, height = window.innerHeight;
  renderer.setSize(width, height, false);
  camera.aspect = width / height;
  // The scene's centre in the middle of what the panel leaves free, not behind the panel.
  const panel = document.getElementById('panel').getBoundingClientRect();
  camera.setViewOffset(width, height, -Math.min(panel.right, width / 2) / 2, 0, width, height);
  camera.updateProjectionMatrix();
  render();
}
window.addEventListener('resize', resize);
controls.addEventListener('change', render);

function tick(now) {
  if (playing) {
    if (lastTick !== null) playTime += ((now - lastTick) / 1000) * Number(speedSelect.value);
    lastTick = now;
    const k = Math.floor(playTime / period);
    if (k >= frameCount - 1) setPlaying(false);
    showFrame(k);
  }
  requestAnimationFrame(tick);
}

resize();
setFrame(0);
requestAnimationFrame(tick);

// For tests and the console: the camera, a world point's position on the page (CSS pixels), and
// the current frame: the cycle of the time line shown (frameCount cycles in all).
window.jointlyViewer = {
  camera, renderer, scene, episodes, frameCount, setFrame, setPlaying,
  get frame() { return frame; },
  get playing() { return playing; },
  handPosition: (k = 0) => shown[k].markers.hand.position.toArray(),
  project(point) {
    const p = vec(point).project(camera);
    const rect = canvas.getBoundingClientRect();
    return [rect.left + ((p.x + 1) / 2) * rect.width, rect.top + ((1 - p.y) / 2) * rect.height];
  },
  ready: true,
  readyAt: performance.now(),  // ms since the page's navigation started
};
