#!/usr/bin/env bash
# Sets up, builds, and runs plumb's main job on the bundled default scene: plumb check,
# which renders it with the reference (raster-equivalent, and the path tracer for the
# ground-truth view) and with headless OpenGL (the pbr-ibl reference program), compares
# them and writes an HTML report to out/check/index.html.
# Usage: tools/demo.sh [SCENE]   (default scenes/default/default.json)
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-scenes/default/default.json}"
tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
mkdir -p out
plumb=build/release/plumb
"$plumb" info "$scene"
"$plumb" check "$scene" -o out/check --spp 64
echo "demo: report in out/check/index.html"
