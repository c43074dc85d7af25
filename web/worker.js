// Decodes and projects a light probe off the page's thread: the same wasm
// module as the page, loaded a second time in this worker. The page posts
// {id, name, bytes}; the worker answers {id, stage} while it works and then
// {id, probe...} or {id, error}. The page's first message hands over the
// wasm module it compiled, so the worker does not fetch and compile again.
//
// It also computes exact irradiance maps (the native job's function,
// compute_exact_map): the page posts {exact, name, layout, width, height,
// pixels} and gets {exact, fraction} as it goes, then {exact, map...} or
// {exact, error}. It computes the status line's certified minimum of E_L
// and the SH error against the exact map (compute_derived, the native
// jobs' functions): {derived, kind, radiance, order, window, width, height,
// map} answers {derived, values} or {derived, error}. And it runs the ?bench tables: {bench: topic} answers
// {bench, markdown} or {bench, error}.
import init, { decode_probe, compute_exact_map, compute_derived, bench_table } from "./shlab.js";

let ready = null;

// The page's start marks (src/app/web/mod.rs's mark) have nothing to time here.
self.shlabMark = () => {};

// The wasm's progress hook while an exact map is computed (a global: the
// module imports it by name). Posts at most every 2%.
let exactJob = null;
let lastFraction = -1;
self.shlabExactProgress = (fraction) => {
  if (exactJob === null || (fraction - lastFraction < 0.02 && fraction < 1)) return;
  lastFraction = fraction;
  self.postMessage({ exact: exactJob, fraction });
};

function exactMap(m) {
  exactJob = m.exact;
  lastFraction = -1;
  try {
    const map = compute_exact_map(m.name, m.layout, m.width, m.height, m.pixels);
    const values = map.values();
    self.postMessage({ exact: m.exact, width: map.width(), height: map.height(), values, seconds: map.seconds(), texels: map.texels() }, [values.buffer]);
    map.free();
  } catch (e) {
    const trapped = e instanceof WebAssembly.RuntimeError || e instanceof RangeError;
    self.postMessage({ exact: m.exact, error: m.name + ": the exact irradiance stopped in the worker (" + String(e && e.message || e) + ")", restart: trapped });
  } finally {
    exactJob = null;
  }
}

function derived(m) {
  try {
    const values = compute_derived(m.kind, m.radiance, m.order, m.window, m.width, m.height, m.map);
    self.postMessage({ derived: m.derived, values }, [values.buffer]);
  } catch (e) {
    const trapped = e instanceof WebAssembly.RuntimeError || e instanceof RangeError;
    self.postMessage({ derived: m.derived, error: "the worker's " + m.kind + " stopped (" + String(e && e.message || e) + ")", restart: trapped });
  }
}

function benchTable(m) {
  try {
    self.postMessage({ bench: m.bench, markdown: bench_table(m.bench) });
  } catch (e) {
    self.postMessage({ bench: m.bench, error: String(e && e.message || e) });
  }
}

self.onmessage = async (event) => {
  if ("module" in event.data) {
    ready = init(event.data.module ? { module_or_path: event.data.module } : undefined);
    return;
  }
  const { id, name, bytes } = event.data;
  try {
    await (ready ??= init());
  } catch (e) {
    // The module did not start here: the page decodes this one itself
    // (and steps the exact map itself).
    const { exact, derived, bench } = event.data;
    self.postMessage({ id, exact, derived, bench, fatal: String(e && e.message || e) });
    return;
  }
  if ("derived" in event.data) return derived(event.data);
  if ("exact" in event.data) return exactMap(event.data);
  if ("bench" in event.data) return benchTable(event.data);
  try {
    self.postMessage({ id, stage: "decoding", fraction: 0.1 });
    const unprojected = decode_probe(name, new Uint8Array(bytes));
    self.postMessage({ id, stage: "projecting", fraction: 0.5 });
    const decoded = unprojected.project();
    const pixels = decoded.pixels();
    const smallPixels = decoded.small_pixels();
    const radiance = decoded.radiance();
    self.postMessage({
      id,
      name: decoded.name(),
      layout: decoded.layout(),
      width: decoded.width(),
      height: decoded.height(),
      pixels,
      smallWidth: decoded.small_width(),
      smallHeight: decoded.small_height(),
      smallPixels,
      radiance,
      seconds: decoded.project_seconds(),
      report: decoded.report(),
    }, [pixels.buffer, smallPixels.buffer, radiance.buffer]);
    decoded.free();
  } catch (e) {
    // A decode error is a string naming the file. A trap or a failed
    // allocation leaves this wasm instance unusable: say what happened and
    // ask the page for a fresh worker.
    const trapped = e instanceof WebAssembly.RuntimeError || e instanceof RangeError;
    const error = trapped
      ? name + ": decoding stopped (" + String(e.message || e) + "); the probe may be too large for the " +
        "browser's memory (4 GiB of WebAssembly memory at most, probes up to 8192×4096 texels)"
      : String(e && e.message || e);
    self.postMessage({ id, error, restart: trapped });
  }
};
