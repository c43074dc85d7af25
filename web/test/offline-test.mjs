// The lecture hall without Wi-Fi (issue 28): the built web folder, served
// under a course's sub-path (/course/shlab/) with `Cache-Control: no-store`
// (so the browser's HTTP cache cannot stand in for the service worker), is
// opened once in headless Chromium; the network is cut; a reload must open
// and draw the app (real pixels: a lit sphere, a viewport that is not
// uniform) with navigator.serviceWorker.controller set and every response
// from the service worker (web/sw.js). Then the update path: a new build
// published half-way (a sw.js whose files the host does not serve yet)
// must not install; a whole new build waits, the page offers "reload to
// update", and after it the page runs the new build only, with the old
// build's cache gone.
//
// Fails on any console error, uncaught exception, CSP violation or request
// to another origin, as browser-test.mjs does.
//
// Usage: node web/test/offline-test.mjs [DIST_DIR] [OUT_DIR]
import { chromium } from "playwright-core";
import crypto from "node:crypto";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { BASE_FLAGS, WEBGPU_FLAGS } from "./serve.mjs";
import { decodePng, stats } from "./png.mjs";

const dist = path.resolve(process.argv[2] || "web/dist");
const out = path.resolve(process.argv[3] || "target/offline-test");
fs.mkdirSync(out, { recursive: true });
const started = Date.now();

/// The course's path on the host: the page must work below the root.
const BASE = "/course/shlab/";
/// Loading the wasm and the first frame on SwiftShader under load (the
/// slowest start browser-test.mjs has seen is 12.9 s).
const START_TIMEOUT_MS = 60_000;
/// The service worker's install: 11 files, 12 MB, from this machine.
const INSTALL_TIMEOUT_MS = 30_000;
/// The viewport's centre must be lit: browser-test.mjs's bound for the sphere.
const SPHERE_MIN_MEAN = 40;
/// A drawn viewport is not uniform: browser-test.mjs's bound for a blank canvas.
const VIEWPORT_MIN_SD = 10;

const MIME = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm", ".exr": "application/octet-stream" };
const sha256 = (bytes) => crypto.createHash("sha256").update(bytes).digest("hex");

// --- the host ---------------------------------------------------------------
/// What the host serves beyond the folder's files: path → bytes (a new build).
let overrides = {};
/// Requests that reached the host, by path.
const served = [];
/// The hall's Wi-Fi is gone: the host drops every connection. (Playwright's
/// setOffline cuts the page and its workers, not the browser's own update
/// check of sw.js, which must fail too.)
let hostDown = false;
const server = http.createServer((req, res) => {
  const url = new URL(req.url, "http://127.0.0.1");
  served.push(url.pathname);
  if (hostDown) { req.socket.destroy(); return; }
  if (url.pathname === BASE.slice(0, -1)) { res.writeHead(301, { Location: BASE }); res.end(); return; }
  if (!url.pathname.startsWith(BASE)) { res.writeHead(404); res.end(); return; }
  const rel = decodeURIComponent(url.pathname.slice(BASE.length)) || "index.html";
  const file = path.join(dist, rel);
  let body = overrides[rel];
  if (body === undefined) {
    if (!file.startsWith(dist + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) { res.writeHead(404); res.end(); return; }
    body = fs.readFileSync(file);
  }
  res.writeHead(200, { "Content-Type": MIME[path.extname(rel)] || "application/octet-stream", "Cache-Control": "no-store" });
  res.end(body);
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const origin = `http://127.0.0.1:${server.address().port}`;
const home = origin + BASE;

// The built service worker names the build and each file's hash.
const swText = fs.readFileSync(path.join(dist, "sw.js"), "utf8");
const buildA = (swText.match(/^const BUILD = "([^"]+)";/m) || [])[1];
const filesA = JSON.parse((swText.match(/^const FILES = (\{.*\});/m) || [])[1] || "{}");

/// sw.js of another build: `changed` (path → new bytes) replaces those files' hashes.
function swOf(build, changed) {
  const files = { ...filesA };
  for (const [rel, bytes] of Object.entries(changed)) files[rel] = sha256(bytes);
  return Buffer.from(swText
    .replace(/^const BUILD = "[^"]+";/m, `const BUILD = "${build}";`)
    .replace(/^const FILES = \{.*\};/m, `const FILES = ${JSON.stringify(files)};`));
}

// --- the browser --------------------------------------------------------------
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); console.log(`${ok ? "ok  " : "FAIL"} ${what}`); };
const errors = [];
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: [...BASE_FLAGS, ...WEBGPU_FLAGS] });
const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
const page = await context.newPage();
/// The one request the test makes fail on purpose (offline, outside the build).
const UNCACHED = "not-in-the-build.txt";
page.on("console", (m) => {
  if (m.type() === "error" && !m.location().url.endsWith(UNCACHED)) errors.push(`${m.text()} (${m.location().url})`);
});
page.on("pageerror", (e) => errors.push(String(e)));
page.on("request", (r) => {
  const url = r.url();
  if (!url.startsWith(origin + "/") && !url.startsWith("data:") && !url.startsWith("blob:")) errors.push(`request to another origin: ${url}`);
});
/// Responses the page got while offline, and whether the service worker gave each.
let offlineResponses = null;
page.on("response", (r) => { if (offlineResponses) offlineResponses.push({ url: r.url(), sw: r.fromServiceWorker() }); });
await page.addInitScript(() => {
  window.shlabCspViolations = [];
  document.addEventListener("securitypolicyviolation", (e) => window.shlabCspViolations.push(`${e.violatedDirective} blocked ${e.blockedURI}`));
});

/// Polls `fn` in the page (page.evaluate: the page's CSP blocks playwright's waitForFunction).
async function waitUntil(fn, arg, timeout, what) {
  const end = Date.now() + timeout;
  for (;;) {
    const value = await page.evaluate(fn, arg).catch(() => false);
    if (value) return value;
    if (Date.now() > end) throw new Error(`timed out after ${timeout} ms waiting for ${what}`);
    await new Promise((ok) => setTimeout(ok, 200));
  }
}

/// Waits for the app's first drawn frame (or the page's failure message).
async function started_() {
  await waitUntil(() => window.shlabFirstFrame !== undefined || document.getElementById("status")?.className === "error",
    null, START_TIMEOUT_MS, "the app's first frame");
  const failed = await page.evaluate(() => document.getElementById("status").className === "error" ? document.getElementById("status").innerText : "");
  if (failed) throw new Error(`the page reports: ${failed}`);
  // A few frames past the first, as a student would see it.
  await page.evaluate(() => new Promise((ok) => { let n = 0; const f = () => (++n >= 10 ? ok() : requestAnimationFrame(f)); requestAnimationFrame(f); }));
}

/// This scope's SH Lab caches, with how many files each holds.
const ourCaches = () => page.evaluate(async (scope) => {
  const out = {};
  for (const name of await caches.keys()) {
    if (name.startsWith("shlab " + scope + " ")) out[name.slice(scope.length + 7)] = (await (await caches.open(name)).keys()).length;
  }
  return out;
}, BASE);

/// The app.js the page gets now (through its service worker, if any).
const appJs = () => page.evaluate(async () => (await fetch("app.js")).text());

try {
  check(Boolean(buildA) && Object.keys(filesA).length >= 6, `${dist}/sw.js names its build and files (build ${buildA}, ${Object.keys(filesA).length} files)`);

  // 1. One visit, online.
  await page.goto(home + "#order=2");
  await started_();
  const state = await waitUntil(() => ["ready", "install failed", "not registered"].includes(window.shlabOffline?.state) && window.shlabOffline.state,
    null, INSTALL_TIMEOUT_MS, "the service worker's install");
  const first = await page.evaluate(async () => {
    const r = await navigator.serviceWorker.getRegistration();
    return { scope: r && r.scope, active: r && r.active && r.active.state, controlled: Boolean(navigator.serviceWorker.controller) };
  });
  check(state === "ready" && first.active === "activated", `after one visit the service worker is active (${state}, ${first.active})`);
  check(first.scope === home, `its scope is the course's path (${first.scope})`);
  check(!first.controlled, "the first visit ran from the network (no page is claimed)");
  const cachesA = await ourCaches();
  check(JSON.stringify(cachesA) === JSON.stringify({ [buildA]: Object.keys(filesA).length }), `one cache, build ${buildA}'s ${Object.keys(filesA).length} files: ${JSON.stringify(cachesA)}`);

  // 2. The network gone: a reload opens and draws the app.
  await context.setOffline(true);
  hostDown = true;
  offlineResponses = [];
  const before = served.length;
  await page.reload();
  await started_();
  const shot = path.join(out, "offline.png");
  const img = decodePng(await page.screenshot({ path: shot }));
  const sphere = stats(img, 0.55, 0.35, 0.75, 0.55);
  const viewport = stats(img, 0.3, 0.0, 1.0, 0.85);
  console.log(`offline reload: screenshot ${shot}; sphere mean ${sphere.mean.toFixed(1)}, viewport sd ${viewport.sd.toFixed(1)}`);
  check(sphere.mean > SPHERE_MIN_MEAN, `offline, the sphere is lit (mean ${sphere.mean.toFixed(1)} > ${SPHERE_MIN_MEAN})`);
  check(viewport.sd > VIEWPORT_MIN_SD, `offline, the viewport is drawn (sd ${viewport.sd.toFixed(1)} > ${VIEWPORT_MIN_SD})`);
  const controller = await page.evaluate(() => navigator.serviceWorker.controller && navigator.serviceWorker.controller.scriptURL);
  check(controller === home + "sw.js", `offline, navigator.serviceWorker.controller is set (${controller})`);
  // A lesson's probe comes from the cache too.
  const probe = await page.evaluate(async () => { const r = await fetch("probes/forest.exr"); return r.ok ? (await r.arrayBuffer()).byteLength : r.status; });
  check(probe === fs.statSync(path.join(dist, "probes/forest.exr")).size, `offline, a bundled probe loads (${probe} bytes)`);
  // The network really is gone: what the build does not hold fails.
  const uncached = await page.evaluate((f) => fetch(f).then((r) => "HTTP " + r.status, (e) => "failed: " + e.message), UNCACHED);
  check(uncached.startsWith("failed"), `offline, a file outside the build cannot be fetched (${uncached})`);
  const missed = offlineResponses.filter((r) => !r.sw && !r.url.startsWith("data:"));
  check(offlineResponses.length >= 5 && missed.length === 0,
    `offline, all ${offlineResponses.length} responses came from the service worker${missed.length ? `; not: ${missed.map((r) => r.url).join(", ")}` : ""}`);
  const tried = served.slice(before);
  check(tried.every((p) => p === BASE + "sw.js"), `offline, only the browser's update check of sw.js tried the host (tried: ${tried.join(", ") || "nothing"})`);
  offlineResponses = null;
  await context.setOffline(false);
  hostDown = false;

  // 3. A deploy caught half-way: the new sw.js is up, its app.js not yet.
  const appB = Buffer.concat([fs.readFileSync(path.join(dist, "app.js")), Buffer.from("\n// build B\n")]);
  overrides = { "sw.js": swOf("half-deployed", { "app.js": appB }) };
  const half = await page.evaluate(async () => {
    const r = await navigator.serviceWorker.getRegistration();
    await r.update().catch(() => {});
    for (let i = 0; i < 150 && r.installing; i++) await new Promise((ok) => setTimeout(ok, 200));
    return { waiting: Boolean(r.waiting), installing: Boolean(r.installing) };
  });
  const cachesHalf = await ourCaches();
  check(!half.waiting && !half.installing && JSON.stringify(cachesHalf) === JSON.stringify(cachesA),
    `a half-deployed build does not install; build ${buildA} stays whole (${JSON.stringify(half)}, caches ${JSON.stringify(cachesHalf)})`);

  // 4. The whole new build: it waits, the page offers the update, then runs it alone.
  overrides = { "sw.js": swOf("build-b", { "app.js": appB }), "app.js": appB };
  await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update().catch(() => {}));
  await waitUntil(() => window.shlabOffline.state === "update waiting" && !document.getElementById("update_ready").hidden,
    null, INSTALL_TIMEOUT_MS, "the page's offer of the new build");
  const stillA = await appJs();
  check(!stillA.includes("// build B"), "while the new build waits, the page still gets the old build's files");
  const waitingCaches = await ourCaches();
  check(waitingCaches[buildA] === Object.keys(filesA).length && waitingCaches["build-b"] === Object.keys(filesA).length,
    `both builds are whole while the new one waits: ${JSON.stringify(waitingCaches)}`);
  await page.screenshot({ path: path.join(out, "update-offered.png") });
  const reloaded = page.waitForEvent("load", { timeout: START_TIMEOUT_MS });
  await page.click("#update_ready");
  await reloaded;
  await started_();
  const nowB = await appJs();
  check(nowB.includes("// build B"), "after \"reload to update\" the page runs the new build");
  const cachesB = await ourCaches();
  check(JSON.stringify(cachesB) === JSON.stringify({ "build-b": Object.keys(filesA).length }), `only the new build's cache is left: ${JSON.stringify(cachesB)}`);
  const img2 = decodePng(await page.screenshot({ path: path.join(out, "updated.png") }));
  check(stats(img2, 0.3, 0.0, 1.0, 0.85).sd > VIEWPORT_MIN_SD, "the updated page draws");
} catch (e) {
  failures.push(String(e && e.stack || e));
  console.log(`FAIL ${e && e.stack || e}`);
  await page.screenshot({ path: path.join(out, "failed.png") }).catch(() => {});
}

const csp = await page.evaluate(() => window.shlabCspViolations || []).catch(() => []);
check(csp.length === 0, `no CSP violation${csp.length ? ": " + csp.join(" | ") : ""}`);
check(errors.length === 0, `no console error${errors.length ? ": " + errors.join(" | ") : ""}`);
await browser.close();
server.close();
console.log(`offline test: ${failures.length ? "FAILED" : "passed"} in ${((Date.now() - started) / 1000).toFixed(1)} s`);
process.exit(failures.length ? 1 : 0);
