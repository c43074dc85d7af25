// Decodes and projects a light probe off the page's thread: the same wasm
// module as the page, loaded a second time in this worker. The page posts
// {id, name, bytes}; the worker answers {id, stage} while it works and then
// {id, probe...} or {id, error}.
import init, { decode_probe } from "./shlab.js";

const ready = init();

self.onmessage = async (event) => {
  const { id, name, bytes } = event.data;
  try {
    await ready;
    self.postMessage({ id, stage: "decoding", fraction: 0.1 });
    const decoded = decode_probe(name, new Uint8Array(bytes));
    self.postMessage({ id, stage: "projecting", fraction: 0.5 });
    decoded.project();
    const pixels = decoded.pixels();
    const radiance = decoded.radiance();
    self.postMessage({
      id,
      name: decoded.name(),
      layout: decoded.layout(),
      width: decoded.width(),
      height: decoded.height(),
      pixels,
      radiance,
      seconds: decoded.project_seconds(),
      report: decoded.report(),
    }, [pixels.buffer, radiance.buffer]);
    decoded.free();
  } catch (e) {
    self.postMessage({ id, error: String(e && e.message || e) });
  }
};
