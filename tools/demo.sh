#!/usr/bin/env bash
# Sets up, builds, and runs plumb's main job on the bundled default scene: what it loads
# (plumb info), the reference render (path tracer, 64 spp) and the raster-equivalent
# render, as EXR with PNG previews in out/.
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
"$plumb" render "$scene" -o out/path.exr --spp 64 --preview out/path.png
"$plumb" render "$scene" -o out/raster-equivalent.exr --integrator raster-equivalent \
    --preview out/raster-equivalent.png
echo "demo: wrote out/path.exr, out/path.png, out/raster-equivalent.exr, out/raster-equivalent.png"
