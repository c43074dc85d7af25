// Where the time to the first frame goes (issue 12: ≤ 3 s in headless
// Chromium). Serves one or more built web folders (web/build.sh), opens
// each in a fresh browser with a fresh profile N times per backend (WebGPU
// on SwiftShader with the browser test's flags, WebGL2 via ?backend=webgl),
// and prints every step of the start in ms since navigation start:
//
//   wasm fetched   the Resource Timing API's responseEnd for shlab_bg.wasm
//   script, backend, compiled, instantiated, started   web/app.js's steps
//   device, fonts, probe decoded, probe projected, renderer, app, pass,
//   upload begins/done, pipeline KEY begins/built, scene encoded
//                  src/app/web/mod.rs's mark() (first time each happens)
//   first pass, first frame   window.shlabFirstPass / shlabFirstFrame
//
// then the median of each step per (folder, backend). Runs of several
// folders are interleaved (run 1 of every folder, then run 2, ...), so
// before/after are measured under the same load: the last table gives each
// folder's median first frame as a ratio of the first folder's. The load
// average is printed with each run (the machine is shared).
//
// Usage: node web/test/first-frame.mjs [--runs N] [--backends webgpu,webgl]
//          [--shots DIR] DIST [DIST...]
// --shots saves a screenshot taken as soon as the first frame is seen.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { BASE_FLAGS, WEBGPU_FLAGS, serve } from "./serve.mjs";

const args = process.argv.slice(2);
let runs = 3;
let backends = ["webgpu", "webgl"];
let shots = null;
const dists = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--runs") runs = Number(args[++i]);
  else if (args[i] === "--backends") backends = args[++i].split(",");
  else if (args[i] === "--shots") shots = path.resolve(args[++i]);
  else dists.push(path.resolve(args[i]));
}
if (!dists.length) dists.push(path.resolve("web/dist"));
if (shots) fs.mkdirSync(shots, { recursive: true });

// The browser test's flags (web/test/serve.mjs).
const BACKENDS = { webgpu: { flags: WEBGPU_FLAGS, query: "" }, webgl: { flags: [], query: "?backend=webgl" } };
/// The deep link the browser test's first frame is timed on.
const HASH = "#order=2&effects=diffuse,specular,sh,background";
/// A page with no frame after this long is reported as never drawn.
const FRAME_TIMEOUT_MS = 60_000;

/// One cold start: a new browser (playwright gives each launch a fresh
/// profile), the page, its steps once the first frame is there.
async function once(origin, backend, shot) {
  const { flags, query } = BACKENDS[backend];
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: [...BASE_FLAGS, ...flags] });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(`${origin}/${query}${HASH}`);
    const end = Date.now() + FRAME_TIMEOUT_MS;
    while (Date.now() < end && !(await page.evaluate(() => window.shlabFirstFrame !== undefined).catch(() => false))) {
      await new Promise((ok) => setTimeout(ok, 25));
    }
    if (shot) await page.screenshot({ path: shot });
    const steps = await page.evaluate(() => {
      const t = { ...(window.shlabStartTimes || {}) };
      const wasm = performance.getEntriesByType("resource").find((e) => e.name.endsWith("shlab_bg.wasm"));
      if (wasm) t["wasm fetched"] = wasm.responseEnd;
      if (window.shlabFirstPass !== undefined) t["first pass"] = window.shlabFirstPass;
      if (window.shlabFirstFrame !== undefined) t["first frame"] = window.shlabFirstFrame;
      return t;
    });
    return { steps, errors };
  } finally {
    await browser.close();
  }
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? (s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2) : NaN;
};

const served = [];
for (const dist of dists) served.push({ dist, ...(await serve(dist)) });
/// results[dist][backend] = [steps per run]
const results = {};
for (let run = 1; run <= runs; run++) {
  for (const backend of backends) {
    for (const { dist, origin } of served) {
      const load = os.loadavg()[0];
      const shot = shots && path.join(shots, `${path.basename(dist)}-${backend}-${run}.png`);
      const { steps, errors } = await once(origin, backend, shot);
      ((results[dist] ??= {})[backend] ??= []).push(steps);
      const line = Object.entries(steps).sort((a, b) => a[1] - b[1]).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(", ");
      console.log(`run ${run} ${backend} ${path.basename(dist)} (load ${load.toFixed(2)}): ${line}`);
      for (const e of errors) console.log(`  page error: ${e}`);
    }
  }
}
for (const { server } of served) server.close();

console.log(`\nmedians of ${runs} run(s), ms since navigation start (load now ${os.loadavg()[0].toFixed(2)}):`);
for (const backend of backends) {
  for (const { dist } of served) {
    const all = results[dist][backend];
    const names = [...new Set(all.flatMap((s) => Object.keys(s)))];
    const rows = names.map((n) => [n, median(all.filter((s) => n in s).map((s) => s[n]))]).sort((a, b) => a[1] - b[1]);
    console.log(`\n${backend}, ${dist}:`);
    for (const [n, v] of rows) console.log(`  ${v.toFixed(0).padStart(6)}  ${n}`);
  }
}
const base = served[0].dist;
console.log(`\nfirst frame, median ms (ratio to ${path.basename(base)} in this run):`);
for (const backend of backends) {
  const b = median(results[base][backend].map((s) => s["first frame"] ?? Infinity));
  for (const { dist } of served) {
    const m = median(results[dist][backend].map((s) => s["first frame"] ?? Infinity));
    console.log(`  ${backend} ${path.basename(dist)}: ${m.toFixed(0)} ms (${(m / b).toFixed(2)}×)${m <= 3000 ? " meets" : " misses"} the 3000 ms goal`);
  }
}
