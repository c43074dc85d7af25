#!/usr/bin/env bash
# Builds the static web folder: web/dist/{index.html, app.js, worker.js, sw.js,
# shlab.js, shlab_bg.wasm, probes/}. It works under any path of any static host.
# Needs the wasm32 target and wasm-bindgen-cli at the Cargo.lock version
# (installed here when missing); runs wasm-opt when it is on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-web/dist}"
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if ! command -v wasm-bindgen >/dev/null || [ "$(wasm-bindgen --version | awk '{print $2}')" != "$version" ]; then
  echo "installing wasm-bindgen-cli $version"
  cargo install wasm-bindgen-cli --version "$version"
fi
rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
# simd128 (the projection and exact-irradiance loops of shlab-core) is set
# for every wasm32 build in .cargo/config.toml. The app crate is built as a
# cdylib here only, so native builds link no shared library.
cargo rustc -p shlab --profile web --locked --lib --target wasm32-unknown-unknown --crate-type cdylib
mkdir -p "$out"
# The name section (function names for stack traces) is 0.25 MB of the
# gzipped bundle: dropped unless SHLAB_WASM_NAMES=1 asks for it (debugging).
names=(--remove-name-section)
[ "${SHLAB_WASM_NAMES:-0}" = 1 ] && names=()
wasm-bindgen --target web --no-typescript "${names[@]}" --out-dir "$out" --out-name shlab \
  target/wasm32-unknown-unknown/web/shlab.wasm
# Binaryen before 116 breaks wasm-bindgen's externref table (the page then
# fails with "WebAssembly.Table.set(): Argument 1 is invalid"): skip those.
opt_version=$(wasm-opt --version 2>/dev/null | grep -o 'version [0-9]*' | awk '{print $2}' || true)
if [ -n "$opt_version" ] && [ "$opt_version" -ge 116 ]; then
  wasm-opt -Oz --enable-reference-types --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-multivalue \
    -o "$out/shlab_bg.wasm" "$out/shlab_bg.wasm" || echo "wasm-opt failed; keeping the unoptimised wasm"
elif [ -n "$opt_version" ]; then
  echo "wasm-opt $opt_version is too old for wasm-bindgen's output (needs 116 or later); skipped"
fi
cp web/index.html web/app.js web/worker.js "$out/"
# Bundled probes are fetched on demand; only the default is in the wasm.
mkdir -p "$out/probes"
cp assets/probes/*.exr "$out/probes/"
# The service worker (web/sw.js: offline after one visit) caches exactly
# this build: every file of the folder with its SHA-256, and the build's
# name, a hash of them all, are written into it. A rebuild with any file
# changed is a new build, which replaces the cached one whole.
files_json=$(cd "$out" && find . -type f ! -name sw.js | sed 's|^\./||' | LC_ALL=C sort | while read -r f; do
  printf '"%s":"%s",' "$f" "$(sha256sum "$f" | cut -d' ' -f1)"
done)
files_json="{${files_json%,}}"
build_id=$(printf '%s' "$files_json" | sha256sum | cut -c1-16)
awk -v build="$build_id" -v files="$files_json" '
  /^const BUILD = / { print "const BUILD = \"" build "\"; // written by web/build.sh"; n++; next }
  /^const FILES = / { print "const FILES = " files "; // written by web/build.sh"; n++; next }
  { print }
  END { if (n != 2) { print "web/build.sh: web/sw.js lacks its BUILD or FILES line" > "/dev/stderr"; exit 1 } }' \
  web/sw.js > "$out/sw.js"
echo "service worker: build $build_id, $(grep -o '":"' "$out/sw.js" | wc -l) files"
echo "built $out: $(du -h "$out/shlab_bg.wasm" | cut -f1) wasm, $(gzip -9c "$out/shlab_bg.wasm" | wc -c | awk '{printf "%.1f MB", $1/1e6}') gzipped"
