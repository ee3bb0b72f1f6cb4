#!/usr/bin/env bash
# tools/compare_builds.sh OLD_PLUMB NEW_PLUMB [WIDTH [SCENE...]]
#
# Renders every bundled scene with two builds of plumb (each with its own GLSL: a binary
# reads the materials/ of its own source tree) and checks that the images are the same bit
# for bit (`idiff -fail 0 -warn 0`): the evidence a refactor asks for where it claims to keep
# the float operations and their order. Each build gets a fresh IBL table cache, so cached
# tables cannot hide a difference in the table builder.
#
#   git worktree add /tmp/old HEAD~3 && (cd /tmp/old && cmake --preset release &&
#       cmake --build --preset release --target plumb)
#   tools/compare_builds.sh /tmp/old/build/release/plumb build/release/plumb
#
# SCENE... (scene files or glTF, e.g. the benchmark scenes of tools/bench_path) are compared
# after the bundled ones; PLUMB_COMPARE_BUNDLED=0 leaves the bundled ones out.
#
# Per scene: the path tracer (8 spp), the local integrator (4 environment samples),
# raster-equivalent with every model (pbr, pbr without IBL, blinn-phong, mirror, unlit), the
# aov layers, and plumb raster with every reference program. Prints one line per
# image (same / DIFFERENT with idiff's summary) and exits 1 if any differs.
set -euo pipefail
if [[ $# -lt 2 ]]; then
    echo "usage: tools/compare_builds.sh OLD_PLUMB NEW_PLUMB [WIDTH [SCENE...]]" >&2
    exit 2
fi
old=$(realpath "$1") new=$(realpath "$2") width=${3:-128}
shift $(($# < 3 ? $# : 3))
extra=("$@")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
command -v idiff >/dev/null || { echo "compare_builds: idiff not found (openimageio-tools)" >&2; exit 2; }
work=$(mktemp -d /tmp/plumb-compare-builds.XXXXXX)
trap 'rm -rf "$work"' EXIT

different=0 total=0
run() {  # run NAME ARGS...: renders with both builds into $work/{old,new}/NAME.exr
    local name=$1
    shift
    for side in old new; do
        local bin=$old
        [[ $side == new ]] && bin=$new
        mkdir -p "$work/$side"
        PLUMB_CACHE_DIR="$work/cache-$side" "$bin" --quiet "$@" -o "$work/$side/$name.exr" \
            --width "$width" >/dev/null 2>"$work/$side/$name.err" || {
            echo "$name: $side build failed: $(tail -1 "$work/$side/$name.err")"
            different=1
            return
        }
    done
    total=$((total + 1))
    if out=$(idiff -fail 0 -warn 0 "$work/old/$name.exr" "$work/new/$name.exr" 2>&1); then
        echo "$name: same"
    else
        echo "$name: DIFFERENT: $(echo "$out" | grep -E 'Mean error|Max error' | tr '\n' ' ')"
        different=1
    fi
}

scenes=()
[[ ${PLUMB_COMPARE_BUNDLED:-1} == 0 ]] || scenes=("$root"/scenes/*.json "$root"/scenes/*/*.json)
for scene in "${scenes[@]}" "${extra[@]}"; do
    scene=$(realpath "$scene")
    s=$(basename "$(dirname "$scene")")_$(basename "${scene%.*}")
    run "$s.path" render "$scene" --spp 8
    run "$s.local" render "$scene" --integrator local --spp 4
    run "$s.raster-equivalent" render "$scene" --integrator raster-equivalent
    run "$s.raster-equivalent-no-ibl" render "$scene" --integrator raster-equivalent --no-ibl
    for model in blinn-phong mirror unlit; do
        run "$s.raster-equivalent-$model" render "$scene" --integrator raster-equivalent \
            --model "$model"
    done
    run "$s.aov" render "$scene" --integrator aov
    for shader in pbr-ibl pbr-direct phong-normalmap mirror unlit-texture skybox; do
        run "$s.$shader" raster "$scene" --shader "$shader"
    done
done
echo "$total images compared: $([[ $different == 0 ]] && echo "all the same bit for bit" || echo "some differ")"
exit $different
