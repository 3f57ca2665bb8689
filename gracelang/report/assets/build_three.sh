#!/bin/sh
# Rebuild three.min.js (and copy three's licence) from npm: three.js 0.187.0 ships no minified
# single-file build any more, so the few classes viewer.js uses are bundled and tree-shaken
# by esbuild into one IIFE that defines the global `THREE` (inlined into every report.html).
# Usage: sh gracelang/report/assets/build_three.sh   (needs node and npm; no network at run time)
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d)
cd "$WORK"
npm init -y >/dev/null
npm install --no-audit --no-fund three@0.187.0 esbuild@0.28.2 >/dev/null
cp "$HERE/three_entry.js" entry.js
npx esbuild entry.js --bundle --minify --format=iife --global-name=THREE \
  --legal-comments=none --target=es2020 \
  --banner:js="/* three.js 0.187.0, MIT licence (LICENSE-three.txt); bundled by build_three.sh */" --outfile="$HERE/three.min.js"
cp node_modules/three/LICENSE "$HERE/LICENSE-three.txt"
rm -rf "$WORK"
