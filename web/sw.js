// Offline after one visit: this service worker keeps one build of the page
// (index.html, app.js, worker.js, shlab.js, shlab_bg.wasm and the bundled
// probes) in a cache named after the build, and answers the page's requests
// for those files from it, so a reload with the network gone still opens
// and draws the app. app.js registers it once the app has started.
//
// web/build.sh writes the two constants below: BUILD, a hash of every
// file's SHA-256, and FILES, each file (relative to this script) with its
// SHA-256. One build, all at once, never a mix of two:
// - install fetches every file past the HTTP cache and checks its hash, so a
//   host caught halfway through a deploy fails the install (the old build
//   stays, and the next visit tries again);
// - a new build waits while a page of the old one is open; the page offers
//   "reload to update", which activates it, and every open page of the old
//   build then reloads (app.js, on controllerchange);
// - activate deletes the older builds' caches, of this scope only: other
//   copies of SH Lab on the same host (another course's path) keep theirs.
// It never claims pages it did not load: a first visit runs from the
// network, and the next load runs from the cache.
const BUILD = "unbuilt"; // written by web/build.sh
const FILES = {}; // written by web/build.sh: { "path": "sha256 hex" }

const SCOPE = new URL(self.registration.scope);
const PREFIX = "shlab " + SCOPE.pathname + " ";
const CACHE = PREFIX + BUILD;
const BUILT = Object.keys(FILES).length > 0;

function hex(buffer) {
  return [...new Uint8Array(buffer)].map((b) => b.toString(16).padStart(2, "0")).join("");
}

async function precache() {
  const cache = await caches.open(CACHE);
  try {
    await Promise.all(Object.entries(FILES).map(async ([path, sha256]) => {
      const url = new URL(path, SCOPE);
      const response = await fetch(url, { cache: "no-store" });
      if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
      const bytes = await response.arrayBuffer();
      const got = hex(await crypto.subtle.digest("SHA-256", bytes));
      if (got !== sha256) throw new Error(`${path} is not build ${BUILD}'s (SHA-256 ${got}, expected ${sha256}): the host is mid-deploy?`);
      // Content-Type matters: WebAssembly.compileStreaming needs application/wasm.
      const type = response.headers.get("Content-Type") || "application/octet-stream";
      await cache.put(url, new Response(bytes, { headers: { "Content-Type": type } }));
    }));
  } catch (e) {
    await caches.delete(CACHE);
    throw e;
  }
}

self.addEventListener("install", (event) => {
  if (BUILT) event.waitUntil(precache());
});

self.addEventListener("activate", (event) => {
  event.waitUntil((async () => {
    for (const name of await caches.keys()) {
      if (name.startsWith(PREFIX) && name !== CACHE) await caches.delete(name);
    }
  })());
});

// The page's "reload to update" (app.js) activates a waiting build.
self.addEventListener("message", (event) => {
  if (event.data === "activate") self.skipWaiting();
  else if (event.data === "build" && event.source) event.source.postMessage({ build: BUILD });
});

self.addEventListener("fetch", (event) => {
  const request = event.request;
  if (!BUILT || request.method !== "GET") return;
  const url = new URL(request.url);
  if (url.origin !== SCOPE.origin || !url.pathname.startsWith(SCOPE.pathname)) return;
  let path = decodeURIComponent(url.pathname.slice(SCOPE.pathname.length));
  if (path === "" && request.mode === "navigate") path = "index.html";
  // Not one of this build's files: the network, as without a worker.
  if (!Object.hasOwn(FILES, path)) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    return (await cache.match(new URL(path, SCOPE))) || fetch(request);
  })());
});
