// Drive an lfoc preview page in headless Chromium over the DevTools protocol, with no
// dependency but Node itself: Chromium speaks the protocol on file descriptors 3 (commands in)
// and 4 (replies out) with --remote-debugging-pipe, NUL-separated JSON.
//
//   node crates/lfoc/tests/browser/drive.mjs --chromium /usr/bin/chromium --page PAGE.html --out DIR
//
// Writes DIR/t0.png, t1.png, t2.png (the viewport at three instants), DIR/full.png (the whole
// page), and prints one JSON report on stdout that crates/lfoc/tests/preview.rs judges: console
// errors, failed or non-file requests, the first frame's time, pixel measurements of the
// screenshots, and what the slider, play button and a task click did. Exits 1 only when the
// browser could not be driven at all.

import { spawn } from "node:child_process";
import { mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { inflateSync } from "node:zlib";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []),
);
const WIDTH = 1440, HEIGHT = 1000;
const deadline = setTimeout(() => fail("timed out after 90 s"), 90_000);

function fail(message) {
  process.stdout.write(JSON.stringify({ fatal: message }) + "\n");
  cleanup();
  process.exit(1);
}

// ---------------------------------------------------------------------------------------------
// The browser and the protocol.

const profile = mkdtempSync(join(tmpdir(), "lfoc-preview-profile-"));
const chrome = spawn(args.chromium, [
  "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars", "--mute-audio",
  `--user-data-dir=${profile}`, `--window-size=${WIDTH},${HEIGHT}`, "--remote-debugging-pipe", "about:blank",
], { stdio: ["ignore", "ignore", "pipe", "pipe", "pipe"] });
let stderr = "";
chrome.stderr.on("data", (d) => { stderr = (stderr + d).slice(-4000); });
chrome.on("exit", (code) => { if (!finished) fail(`chromium exited (${code}): ${stderr}`); });
let finished = false;
function cleanup() {
  clearTimeout(deadline);
  try { chrome.kill("SIGKILL"); } catch {}
  try { rmSync(profile, { recursive: true, force: true }); } catch {}
}

const toChrome = chrome.stdio[3], fromChrome = chrome.stdio[4];
let nextId = 1, buffer = Buffer.alloc(0);
const waiting = new Map(), listeners = [];
fromChrome.on("data", (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  let end;
  while ((end = buffer.indexOf(0)) >= 0) {
    const message = JSON.parse(buffer.subarray(0, end).toString("utf8"));
    buffer = buffer.subarray(end + 1);
    if (message.id && waiting.has(message.id)) {
      const { ok, no, method } = waiting.get(message.id);
      waiting.delete(message.id);
      if (message.error) no(new Error(`${method}: ${message.error.message}`)); else ok(message.result);
    } else if (message.method) {
      for (const l of listeners) l(message);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toChrome.write(JSON.stringify({ id, method, params, ...(sessionId ? { sessionId } : {}) }) + "\0");
  return new Promise((ok, no) => waiting.set(id, { ok, no, method }));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---------------------------------------------------------------------------------------------
// PNG decoding (8-bit RGB or RGBA, not interlaced: what Chromium writes) for the pixel checks.

function decodePng(data) {
  let pos = 8, width = 0, height = 0, colour = 0;
  const idat = [];
  while (pos < data.length) {
    const length = data.readUInt32BE(pos), type = data.toString("latin1", pos + 4, pos + 8);
    const body = data.subarray(pos + 8, pos + 8 + length);
    if (type === "IHDR") {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error("unsupported PNG");
      colour = body[9];
    } else if (type === "IDAT") idat.push(body);
    pos += 12 + length;
  }
  const channels = colour === 6 ? 4 : colour === 2 ? 3 : 0;
  if (!channels) throw new Error(`unsupported PNG colour type ${colour}`);
  const raw = inflateSync(Buffer.concat(idat)), stride = width * channels;
  const out = Buffer.alloc(width * height * 3);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)], line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? line[x - channels] : 0, b = prev[x], c = x >= channels ? prev[x - channels] : 0;
      let add = 0;
      if (filter === 1) add = a;
      else if (filter === 2) add = b;
      else if (filter === 3) add = (a + b) >> 1;
      else if (filter === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); add = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      line[x] = (line[x] + add) & 255;
    }
    for (let x = 0; x < width; x++) for (let k = 0; k < 3; k++) out[(y * width + x) * 3 + k] = line[x * channels + k];
    prev = line;
  }
  return { width, height, pixels: out };
}

const px = (img, x, y) => { const o = (y * img.width + x) * 3; return [img.pixels[o], img.pixels[o + 1], img.pixels[o + 2]]; };
const differs = (a, b, tolerance) => Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]) + Math.abs(a[2] - b[2]) > tolerance;
function region(rect, img) {
  const c = (v, hi) => Math.max(0, Math.min(hi, Math.round(v)));
  return { x0: c(rect.x0, img.width), y0: c(rect.y0, img.height), x1: c(rect.x1, img.width), y1: c(rect.y1, img.height) };
}
// Fraction of the pixels of `rect` that are not the background colour.
function drawnFraction(img, rect, background) {
  const r = region(rect, img);
  let n = 0, drawn = 0;
  for (let y = r.y0; y < r.y1; y++) for (let x = r.x0; x < r.x1; x++) { n++; if (differs(px(img, x, y), background, 24)) drawn++; }
  return n ? drawn / n : 0;
}
// Fraction of the pixels of `rect` that differ between two screenshots.
function changedFraction(a, b, rect) {
  const r = region(rect, a);
  let n = 0, changed = 0;
  for (let y = r.y0; y < r.y1; y++) for (let x = r.x0; x < r.x1; x++) { n++; if (differs(px(a, x, y), px(b, x, y), 24)) changed++; }
  return n ? changed / n : 0;
}
const union = (a, b) => (!a ? b : !b ? a : { x0: Math.min(a.x0, b.x0), y0: Math.min(a.y0, b.y0), x1: Math.max(a.x1, b.x1), y1: Math.max(a.y1, b.y1) });

// ---------------------------------------------------------------------------------------------
// The run.

async function main() {
  const consoleErrors = [], requests = [], failedRequests = [];
  listeners.push((m) => {
    const p = m.params || {};
    if (m.method === "Runtime.consoleAPICalled" && (p.type === "error" || p.type === "assert")) {
      consoleErrors.push(p.args.map((a) => a.value ?? a.description ?? "").join(" "));
    } else if (m.method === "Runtime.exceptionThrown") {
      consoleErrors.push(`exception: ${p.exceptionDetails.exception?.description ?? p.exceptionDetails.text}`);
    } else if (m.method === "Log.entryAdded" && p.entry.level === "error") {
      consoleErrors.push(`log: ${p.entry.text} ${p.entry.url ?? ""}`.trim());
    } else if (m.method === "Network.requestWillBeSent") {
      requests.push(p.request.url.slice(0, 200));
    } else if (m.method === "Network.loadingFailed") {
      failedRequests.push(`${p.errorText} ${p.type ?? ""}`);
    }
  });
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
  const s = (method, params) => send(method, params, sessionId);
  for (const domain of ["Page", "Runtime", "Network", "Log"]) await s(`${domain}.enable`);
  await s("Emulation.setDeviceMetricsOverride", { width: WIDTH, height: HEIGHT, deviceScaleFactor: 1, mobile: false });
  const loaded = new Promise((ok) => listeners.push((m) => { if (m.method === "Page.loadEventFired") ok(); }));
  await s("Page.navigate", { url: pathToFileURL(resolve(args.page)).href });
  await loaded;
  const evaluate = async (expression) => {
    const r = await s("Runtime.evaluate", { expression, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) throw new Error(`${expression}: ${r.exceptionDetails.exception?.description ?? r.exceptionDetails.text}`);
    return r.result.value;
  };
  for (let i = 0; i < 200 && !(await evaluate("!!(window.lfocPreview && lfocPreview.ready)")); i++) await sleep(50);
  if (!(await evaluate("!!(window.lfocPreview && lfocPreview.ready)"))) throw new Error("the page never became ready");
  const firstFrameMs = await evaluate("lfocPreview.firstFrameMs");
  const marks = await evaluate("lfocPreview.marks");
  const frames = () => evaluate("new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(() => ok(true))))");
  const shoot = async (name, full = false) => {
    const params = { format: "png" };
    if (full) {
      await evaluate("window.scrollTo(0, 0)");
      const h = await evaluate("document.documentElement.scrollHeight");
      await s("Emulation.setDeviceMetricsOverride", { width: WIDTH, height: h, deviceScaleFactor: 1, mobile: false });
      await frames();
    }
    const { data } = await s("Page.captureScreenshot", params);
    if (full) {
      await s("Emulation.setDeviceMetricsOverride", { width: WIDTH, height: HEIGHT, deviceScaleFactor: 1, mobile: false });
      await frames();
    }
    const bytes = Buffer.from(data, "base64");
    writeFileSync(join(args.out, name), bytes);
    return decodePng(bytes);
  };

  // Three instants: the start, the middle of the task list, just before the end of the motion.
  const duration = await evaluate("lfocPreview.duration");
  const tasks = await evaluate("lfocPreview.tasks");
  const instants = [0, tasks[Math.floor(tasks.length / 2)].start_time + 0.05, Math.max(0, duration - 0.05)];
  const background = await evaluate("lfocPreview.background");
  const view = await evaluate("lfocPreview.view()");
  const moving = await evaluate("JSON.stringify(lfocPreview.movingLinks())");
  const surfaces = await evaluate("JSON.stringify(lfocPreview.labels('surface'))");
  const robot = await evaluate("JSON.stringify(lfocPreview.labels('link').concat(lfocPreview.labels('hand')))");
  const shots = [], armRects = [];
  for (const [k, t] of instants.entries()) {
    await evaluate(`lfocPreview.seek(${t})`);
    await frames();
    armRects.push(await evaluate(`lfocPreview.rect(${moving})`));
    const robotRect = await evaluate(`lfocPreview.rect(${robot})`);
    const tableRect = await evaluate(`lfocPreview.rect(${surfaces})`);
    const img = await shoot(`t${k}.png`);
    shots.push({
      time: t, img,
      robot: robotRect && drawnFraction(img, robotRect, background),
      table: tableRect && drawnFraction(img, tableRect, background),
      robotRect, tableRect,
    });
  }
  const armChange = [[0, 1], [1, 2]].map(([a, b]) => changedFraction(shots[a].img, shots[b].img, union(armRects[a], armRects[b])));
  // A corner of the view that nothing moves through: identical in every screenshot.
  const corner = { x0: view.x1 - 60, y0: view.y0 + 50, x1: view.x1 - 10, y1: view.y0 + 80 };
  const cornerChange = changedFraction(shots[0].img, shots[2].img, corner);

  // The slider: a click at 75 % of its track seeks there.
  const slider = await evaluate("(() => { const r = document.getElementById('slider').getBoundingClientRect(); return { x: r.left, y: r.top + r.height / 2, w: r.width }; })()");
  const click = async (x, y) => {
    for (const type of ["mousePressed", "mouseReleased"]) await s("Input.dispatchMouseEvent", { type, x, y, button: "left", clickCount: 1 });
    await frames();
  };
  await click(slider.x + 0.75 * slider.w, slider.y);
  const afterSlider = await evaluate("lfocPreview.time()");
  // Play for 600 ms of wall time, then pause.
  await evaluate("lfocPreview.seek(0)");
  await evaluate("document.getElementById('play').click()");
  await sleep(600);
  const playing = await evaluate("lfocPreview.playing()");
  await evaluate("document.getElementById('play').click()");
  const afterPlay = await evaluate("lfocPreview.time()");
  // A click on the last task in the list jumps to its start and highlights it.
  const last = tasks.length - 1;
  const item = await evaluate(`(() => { const li = document.querySelector('#tasks li[data-task="${last}"]'); li.scrollIntoView(); const r = li.getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; })()`);
  await click(item.x, item.y);
  const afterTask = await evaluate("({ t: lfocPreview.time(), task: lfocPreview.currentTask(), highlighted: [...document.querySelectorAll('#tasks li.current')].map((li) => li.dataset.task) })");
  await shoot("full.png", true);

  const report = {
    firstFrameMs, marks, duration, consoleErrors, failedRequests,
    foreignRequests: requests.filter((u) => !/^(file|data|blob|about):/.test(u)),
    shots: shots.map(({ img, ...rest }) => rest),
    armChange, cornerChange,
    slider: { expected: 0.75 * duration, got: afterSlider },
    play: { playing, advanced: afterPlay },
    task: { index: last, start: tasks[last].start_time, ...afterTask },
  };
  process.stdout.write(JSON.stringify(report) + "\n");
}

main().then(() => { finished = true; cleanup(); process.exit(0); }, (e) => fail(String(e && e.stack || e)));
