#!/usr/bin/env bash
# Serves the built web folder on 127.0.0.1 (default port 8080) and prints the URL.
set -euo pipefail
cd "$(dirname "$0")/.."
port="${1:-8080}"
dir="${2:-web/dist}"
[ -f "$dir/index.html" ] || { echo "no $dir/index.html: run web/build.sh first" >&2; exit 1; }
echo "SH Lab: http://127.0.0.1:$port/  (Ctrl-C to stop)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$dir"
