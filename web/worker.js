// The app's jobs off the page's thread: the same wasm module as the page,
// loaded a second time in this worker. The page's first message hands over
// the module it compiled, so the worker does not fetch and compile again.
// Then each message is a job, {id, bytes}: the worker runs it (run_job, the
// native thread's function, src/core/model/jobs) and answers {id, progress}
// as it goes and {id, bytes} at the end. It reads none of the bytes. If the
// module cannot start here it answers {id, fatal}; if the wasm traps (out
// of memory, say) its state is gone: it answers {id, trapped} and the page
// starts a fresh worker.
import init, { run_job } from "./shlab.js";

let ready = null;

// The page's start marks (src/app/web/mod.rs's mark) have nothing to time here.
self.shlabMark = () => {};

// The wasm's progress hook for the job it runs (a global: the module
// imports it by name). Posts at most every 2%.
let current = null;
let lastFraction = -1;
self.shlabJobProgress = (fraction) => {
  if (current === null || (fraction - lastFraction < 0.02 && fraction < 1)) return;
  lastFraction = fraction;
  self.postMessage({ id: current, progress: fraction });
};

self.onmessage = async (event) => {
  if ("module" in event.data) {
    ready = init(event.data.module ? { module_or_path: event.data.module } : undefined);
    return;
  }
  const { id, bytes } = event.data;
  try {
    await (ready ??= init());
  } catch (e) {
    self.postMessage({ id, fatal: String(e && e.message || e) });
    return;
  }
  current = id;
  lastFraction = -1;
  try {
    const answer = run_job(new Uint8Array(bytes));
    self.postMessage({ id, bytes: answer }, [answer.buffer]);
  } catch (e) {
    self.postMessage({ id, trapped: String(e && e.message || e) });
  } finally {
    current = null;
  }
};
