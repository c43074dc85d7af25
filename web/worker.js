// Decodes and projects a light probe off the page's thread: the same wasm
// module as the page, loaded a second time in this worker. The page posts
// {id, name, bytes}; the worker answers {id, stage} while it works and then
// {id, probe...} or {id, error}. The page's first message hands over the
// wasm module it compiled, so the worker does not fetch and compile again.
import init, { decode_probe } from "./shlab.js";

let ready = null;

self.onmessage = async (event) => {
  if ("module" in event.data) {
    ready = init(event.data.module ? { module_or_path: event.data.module } : undefined);
    return;
  }
  const { id, name, bytes } = event.data;
  try {
    await (ready ??= init());
  } catch (e) {
    // The module did not start here: the page decodes this one itself.
    self.postMessage({ id, fatal: String(e && e.message || e) });
    return;
  }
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
