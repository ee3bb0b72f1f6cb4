#!/usr/bin/env bash
# Sets up, builds, and runs plumb's main job on the bundled default scene.
# Usage: tools/demo.sh [SCENE]   (default scenes/default/default.json); output in out/
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-scenes/default/default.json}"
tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
mkdir -p out
build/release/plumb info "$scene"
