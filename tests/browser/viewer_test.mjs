// `jointly view` in a real browser: headless Chromium opens the page written from a real
// `jointly reach --out` episode and the test checks what a person would see.
//   - the page reports ready, logs no error and requests nothing but itself and its data: URLs;
//   - at the first and the last frame a screenshot has the robot's colour where the page's camera
//     puts the robot's bodies, and the target marker where it puts the target;
//   - at the last frame the hand marker is drawn within a few pixels of the target;
//   - clicking the middle of the time slider shows the middle cycle, the hand at that cycle's
//     recorded position (read back from the page, and seen in the screenshot);
//   - play advances the frames;
//   - a page of two episodes (the second with failed agents) loads and shows the first robot;
//   - the page of a long episode holds an even sample of its cycles, says so, and shows each
//     cycle of its time line by the sampled cycle at or before it.
// Chromium is driven through its DevTools protocol over a pipe (--remote-debugging-pipe): no
// WebSocket, no driver package whose pinned browser revision could drift from Debian's chromium.
//
// Usage: node viewer_test.mjs JOINTLY_BINARY. Exit 0: passed; 1: failed; 77: skipped (no
// Chromium, or no three.js cache: scripts/setup installs both). JOINTLY_CHROMIUM names another
// browser binary.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

const SKIPPED = 77;
const [jointly] = process.argv.slice(2);
const chromium = process.env.JOINTLY_CHROMIUM || '/usr/bin/chromium';
const width = 1000, height = 700;
const failures = [];

function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}
function skip(why) {
  console.log(`skipped: ${why}`);
  process.exit(SKIPPED);
}

if (!jointly) {
  console.error('usage: node viewer_test.mjs JOINTLY_BINARY');
  process.exit(1);
}
if (!fs.existsSync(chromium)) skip(`no Chromium at ${chromium} (scripts/setup installs it)`);

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'jointly_viewer_'));
process.on('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
const episodeFile = path.join(dir, 'floor_reach.json'), pageFile = path.join(dir, 'floor_reach.html');

function jointlyRun(args) {
  const r = spawnSync(jointly, args, { encoding: 'utf8' });
  return { status: r.status, err: r.stderr };
}
const reach = jointlyRun(['reach', '--target', '0.25', '-0.15', '0.05', '--out', episodeFile]);
if (reach.status !== 0) throw new Error(`jointly reach failed: ${reach.err}`);
const view = jointlyRun(['view', episodeFile, '--out', pageFile]);
if (view.status === 2 && view.err.includes('scripts/setup')) skip(view.err.trim());
if (view.status !== 0) throw new Error(`jointly view failed: ${view.err}`);
const episode = JSON.parse(fs.readFileSync(episodeFile, 'utf8'));
const last = episode.trace.length - 1;
// A second episode of the same task with two failed agents, overlaid on the first in one page.
const failedFile = path.join(dir, 'failed.json'), bothFile = path.join(dir, 'both.html');
for (const args of [['reach', '--target', '0.25', '-0.15', '0.05', '--fail', 'RARM_JOINT3,CHEST_JOINT0', '--out', failedFile],
                    ['view', episodeFile, failedFile, '--out', bothFile]]) {
  const r = jointlyRun(args);
  if (r.status !== 0) throw new Error(`jointly ${args[0]} failed: ${r.err}`);
}
const failedCycles = JSON.parse(fs.readFileSync(failedFile, 'utf8')).trace.length;
// A long episode, the reach's records over and over (12,001 of them): its page holds 5,000
// (view_command.cpp, kMaxPageFrames), evenly spaced, the first and the last among them.
const longFile = path.join(dir, 'long.json'), longPage = path.join(dir, 'long.html');
const longRecords = 12001, keptFrames = 5000;
fs.writeFileSync(longFile, JSON.stringify({ ...episode, trace: Array.from({ length: longRecords }, (_, k) => episode.trace[k % episode.trace.length]) }));
const longView = jointlyRun(['view', longFile, '--out', longPage]);
if (longView.status !== 0) throw new Error(`jointly view failed: ${longView.err}`);

// --- DevTools protocol over the pipe: fd 3 to the browser, fd 4 from it, NUL-separated JSON.
const browser = spawn(chromium, [
  '--headless=new', '--no-sandbox', '--remote-debugging-pipe', '--no-first-run', '--mute-audio',
  '--enable-unsafe-swiftshader', '--use-angle=swiftshader', `--window-size=${width},${height}`,
  `--user-data-dir=${path.join(dir, 'profile')}`, 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let browserLog = '';
browser.stdio[2].on('data', (d) => { browserLog += d; });
const replies = new Map(), listeners = [];
let nextId = 1, received = Buffer.alloc(0);
browser.stdio[4].on('data', (chunk) => {
  received = Buffer.concat([received, chunk]);
  for (let end; (end = received.indexOf(0)) >= 0; received = received.subarray(end + 1)) {
    const message = JSON.parse(received.subarray(0, end).toString('utf8'));
    if (message.id === undefined) listeners.forEach((listen) => listen(message));
    else {
      const reply = replies.get(message.id);
      replies.delete(message.id);
      if (message.error) reply.reject(new Error(message.error.message));
      else reply.resolve(message.result);
    }
  }
});
browser.stdio[3].on('error', () => {});  // writing to a browser that died: its exit says why
// A browser that dies, or hangs, fails the test at once rather than at ctest's timeout.
let browserGone = null;
browser.once('exit', (code, signal) => {
  browserGone = new Error(`chromium exited (${signal ?? code}): ${browserLog.slice(-2000)}`);
  for (const { reject } of replies.values()) reject(browserGone);
});
const watchdog = setTimeout(() => {
  check(false, 'the test finished within 90 s');
  process.exit(1);
}, 90000);
function send(method, params = {}, sessionId = undefined) {
  if (browserGone) return Promise.reject(browserGone);
  const id = nextId++;
  browser.stdio[3].write(JSON.stringify({ id, method, params, sessionId }) + '\0');
  return new Promise((resolve, reject) => replies.set(id, { resolve, reject }));
}

const consoleErrors = [], foreignRequests = [];
listeners.push(({ method, params }) => {
  if (method === 'Runtime.consoleAPICalled' && (params.type === 'error' || params.type === 'assert'))
    consoleErrors.push(params.args.map((a) => a.value ?? a.description).join(' '));
  if (method === 'Runtime.exceptionThrown') consoleErrors.push(params.exceptionDetails.exception?.description ?? params.exceptionDetails.text);
  if (method === 'Log.entryAdded' && params.entry.level === 'error') consoleErrors.push(params.entry.text);
  if (method === 'Network.requestWillBeSent' && !/^(file|data):/.test(params.request.url)) foreignRequests.push(params.request.url);
});

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

async function main() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const page = (method, params) => send(method, params, sessionId);
  for (const domain of ['Runtime', 'Page', 'Log', 'Network']) await page(`${domain}.enable`);
  await page('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor: 1, mobile: false });
  const evaluate = async (expression) => {
    const r = await page('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
    if (r.exceptionDetails) throw new Error(`${expression}: ${r.exceptionDetails.exception?.description ?? r.exceptionDetails.text}`);
    return r.result.value;
  };

  // Navigates to a page and waits until it says it is ready: the time that took, or null.
  const open = async (file) => {
    const started = performance.now();
    await page('Page.navigate', { url: pathToFileURL(file).href });
    for (let ready = false; performance.now() - started < 30000; await sleep(20)) {
      ready = await evaluate('window.jointlyViewer?.ready === true');
      if (ready) return performance.now() - started;
    }
    return null;
  };
  const loadMs = await open(pageFile);
  check(loadMs !== null, `the page reports ready (${loadMs?.toFixed(0)} ms after navigating)`);
  if (loadMs === null) return;
  const frameCount = await evaluate('jointlyViewer.frameCount');
  check(frameCount === episode.trace.length, `the page has every cycle (${frameCount} frames, ${episode.trace.length} recorded)`);

  const shoot = async () => {
    await evaluate('new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))');
    const { data } = await page('Page.captureScreenshot', { format: 'png' });
    const png = Buffer.from(data, 'base64');
    if (process.env.JOINTLY_VIEWER_SCREENSHOTS)  // a directory: keep every screenshot, to look at
      fs.writeFileSync(path.join(process.env.JOINTLY_VIEWER_SCREENSHOTS, `shot${shots++}.png`), png);
    const overlays = await evaluate('["panel", "controls"].map((id) => { const r = document.getElementById(id).getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })');
    return { ...decodePng(png), overlays };
  };
  let shots = 0;
  const project = (point) => evaluate(`jointlyViewer.project(${JSON.stringify(point)})`);
  const showFrame = async (k) => {
    await evaluate(`jointlyViewer.setFrame(${k})`);
    return shoot();
  };

  for (const [k, name] of [[0, 'first'], [last, 'last']]) {
    const shot = await showFrame(k);
    const bodies = await Promise.all(episode.trace[k].bodies.map(project));
    const box = bounds(bodies, 15);
    const robot = pixels(shot, isRobot);
    const inside = robot.filter(([x, y]) => x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3]);
    check(inside.length > 2000 && inside.length >= 0.98 * robot.length,
          `${name} frame: ${inside.length} of ${robot.length} robot-coloured pixels within the bodies' screen box`);
    const target = await project(episode.target);
    const red = pixels(shot, isTarget).filter(([x, y]) => Math.hypot(x - target[0], y - target[1]) < 40);
    check(red.length > 50, `${name} frame: the target marker is drawn around the target (${red.length} pixels)`);
    if (k === 0) {
      const error = distance(centroid(red), target);
      check(error < 2, `first frame: the target marker is centred on the target (${error.toFixed(2)} px)`);
    } else {
      // The episode ends with the hand within its tolerance of the target, not on it: the drawn
      // hand may be as far from the target as the recorded one projects, plus 2 px.
      const hand = centroid(pixels(shot, isHand));
      const error = distance(hand, target), allowed = distance(await project(episode.trace[k].hand), target) + 2;
      console.log(`measured: hand to target on screen at the last frame ${error.toFixed(2)} px ` +
                  `(final distance ${(1000 * episode.final_distance).toFixed(1)} mm, ${(allowed - 2).toFixed(2)} px projected)`);
      check(error < allowed, `last frame: the hand is drawn within ${allowed.toFixed(1)} px of the target (${error.toFixed(2)} px)`);
      const offset = distance(hand, await project(episode.trace[k].hand));
      check(offset < 2, `last frame: the hand is drawn at its recorded position (${offset.toFixed(2)} px)`);
    }
  }

  // Scrub: a real click in the middle of the slider's track.
  const track = await evaluate('(() => { const r = document.getElementById("slider").getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()');
  const click = { x: track[0] + track[2] / 2, y: track[1] + track[3] / 2, button: 'left', clickCount: 1 };
  await page('Input.dispatchMouseEvent', { type: 'mousePressed', ...click });
  await page('Input.dispatchMouseEvent', { type: 'mouseReleased', ...click });
  const middle = await evaluate('jointlyViewer.frame');
  check(Math.abs(middle - last / 2) <= 0.01 * last, `the slider's middle shows the middle cycle (${middle} of ${last})`);
  const shown = await evaluate('jointlyViewer.handPosition()');
  const recorded = episode.trace[middle].hand;
  const offset = distance(shown, recorded);
  check(offset < 2e-5, `the hand is at cycle ${middle}'s recorded position (${(1e6 * offset).toFixed(1)} µm off)`);
  const seen = distance(centroid(pixels(await shoot(), isHand)), await project(recorded));
  check(seen < 2, `the screenshot has the hand there (${seen.toFixed(2)} px)`);
  const panel = await evaluate('document.getElementById("readout").textContent');
  check(panel.includes(`${middle} / ${last}`), `the panel says cycle ${middle} / ${last}`);

  await evaluate('jointlyViewer.setFrame(0); jointlyViewer.setPlaying(true)');
  await sleep(400);
  const played = await evaluate('jointlyViewer.frame');
  check(played > 0, `play advances the frames (${played} after 0.4 s)`);

  const readyAt = await evaluate('jointlyViewer.readyAt');
  check(await open(bothFile) !== null, 'the page of two episodes reports ready');
  const frames = await evaluate('jointlyViewer.frameCount');
  check(frames === Math.max(failedCycles, episode.trace.length), `its time line is the longer episode's (${frames} frames)`);
  const both = pixels(await showFrame(last), isRobot).length;
  check(both > 2000, `its first robot is drawn (${both} robot-coloured pixels)`);

  check(await open(longPage) !== null, 'the page of a long episode reports ready');
  const longCycles = await evaluate('jointlyViewer.frameCount');
  check(longCycles === longRecords, `its time line is every cycle (${longCycles} of ${longRecords})`);
  const longPanel = await evaluate('document.getElementById("readout").textContent');
  check(longPanel.includes(`${keptFrames} of ${longRecords} cycles`), `its panel says ${keptFrames} of ${longRecords} cycles are shown`);
  for (const cycle of [longRecords - 1, 6000]) {
    // Frame k is record floor(k (records - 1) / (frames - 1)): the last at or before the cycle.
    let shownCycle = 0;
    for (let k = 0; k < keptFrames; ++k) if (Math.floor((k * (longRecords - 1)) / (keptFrames - 1)) <= cycle) shownCycle = Math.floor((k * (longRecords - 1)) / (keptFrames - 1));
    await evaluate(`jointlyViewer.setFrame(${cycle})`);
    const at = distance(await evaluate('jointlyViewer.handPosition()'), episode.trace[shownCycle % episode.trace.length].hand);
    const said = (await evaluate('document.getElementById("readout").textContent')).includes(`${shownCycle} / ${longRecords - 1}`);
    check(at < 2e-5 && said, `at cycle ${cycle} it shows recorded cycle ${shownCycle} (hand ${(1e6 * at).toFixed(1)} µm off, panel ${said ? 'says so' : 'does not say so'})`);
  }

  check(consoleErrors.length === 0, `no console error${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);
  check(foreignRequests.length === 0, `no request leaves the page${foreignRequests.length ? ': ' + foreignRequests.join(' ') : ''}`);
  console.log(`measured: page ${(fs.statSync(pageFile).size / 1e6).toFixed(2)} MB, ready ${loadMs.toFixed(0)} ms after ` +
              `navigating (${readyAt.toFixed(0)} ms by the page's clock)`);
}

// --- Pictures: the colours the page draws with (viewer.js), shaded or antialiased.
const isRobot = (r, g, b) => b > r + 50 && b > g + 30;         // links #2f6db5 and joints #15294a, lit
const isTarget = (r, g, b) => r > 150 && g < 90 && b < 90;     // #d7261e, unlit
const isHand = (r, g, b) => r > 200 && g > 170 && b < 80;      // #ffc400, unlit (the path, #e65100, is redder)
// The pixels of a colour in the 3D view, outside the panel and the controls (they have swatches).
function pixels(shot, colour) {
  const found = [];
  const covered = (x, y) => shot.overlays.some(([left, top, right, bottom]) => x >= left && x < right && y >= top && y < bottom);
  for (let y = 0; y < shot.height; ++y)
    for (let x = 0; x < shot.width; ++x) {
      const i = (y * shot.width + x) * shot.channels;
      if (covered(x, y)) continue;
      if (colour(shot.data[i], shot.data[i + 1], shot.data[i + 2])) found.push([x + 0.5, y + 0.5]);
    }
  return found;
}
const centroid = (points) => points.length ? [0, 1].map((c) => points.reduce((s, p) => s + p[c], 0) / points.length) : [NaN, NaN];
const distance = (a, b) => Math.hypot(...a.map((v, k) => v - b[k]));
const bounds = (points, margin) => [Math.min(...points.map((p) => p[0])) - margin, Math.min(...points.map((p) => p[1])) - margin,
                                    Math.max(...points.map((p) => p[0])) + margin, Math.max(...points.map((p) => p[1])) + margin];

// PNG as Chromium writes screenshots: 8-bit RGB or RGBA, not interlaced.
function decodePng(png) {
  let header = null;
  const compressed = [];
  for (let at = 8; at < png.length;) {
    const length = png.readUInt32BE(at), type = png.toString('latin1', at + 4, at + 8);
    const data = png.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') header = { width: data.readUInt32BE(0), height: data.readUInt32BE(4), depth: data[8], colour: data[9], interlace: data[12] };
    if (type === 'IDAT') compressed.push(data);
    at += 12 + length;
  }
  if (!header || header.depth !== 8 || ![2, 6].includes(header.colour) || header.interlace !== 0)
    throw new Error(`unexpected PNG ${JSON.stringify(header)}`);
  const channels = header.colour === 6 ? 4 : 3, stride = header.width * channels;
  const raw = zlib.inflateSync(Buffer.concat(compressed)), data = Buffer.alloc(header.height * stride);
  for (let y = 0; y < header.height; ++y) {
    const filter = raw[y * (stride + 1)], line = y * (stride + 1) + 1, row = y * stride;
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? data[row + x - channels] : 0, b = y > 0 ? data[row - stride + x] : 0;
      const c = x >= channels && y > 0 ? data[row - stride + x - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const predicted = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      data[row + x] = (raw[line + x] + predicted) & 255;
    }
  }
  return { width: header.width, height: header.height, channels, data };
}

try {
  await main();
} catch (e) {
  check(false, `the test ran to its end: ${e.message}\n${browserLog.slice(-2000)}`);
}
clearTimeout(watchdog);
if (!browserGone) {
  const exited = new Promise((resolve) => browser.once('exit', resolve));
  browser.kill();
  await exited;  // before the profile directory is removed
}
console.log(failures.length ? `${failures.length} check(s) failed` : 'all checks passed');
process.exit(failures.length ? 1 : 0);
