#!/usr/bin/env bash
# tools/fuzz.sh TARGET SECONDS [libFuzzer flags...]
#
# Builds fuzz_TARGET with clang (build/fuzz, configured with -DPLUMB_FUZZ=ON if it is not
# yet) and runs it for SECONDS on one core: one libFuzzer process, in-process, no -jobs or
# -fork unless asked for (extra flags are passed on). Prints executions, coverage (cov/ft),
# the corpus size, the CPU time and every crash found, with the command that replays it.
# TARGET: scene_file gltf image bindings exr (docs/FUZZING.md).
#
#   tools/fuzz.sh gltf 600
#   FUZZ_KEEP_GOING=1 tools/fuzz.sh image 600   # -fork=1: go on after crashes (still 1 core)
#   FUZZ_NO_BUILD=1 tools/fuzz.sh exr 600        # run the binary as built, no rebuild
#
# The seeds (fuzz/corpus/TARGET, read only) and the work corpus (build/fuzz/corpus/TARGET,
# where new inputs go) are both loaded; crashes go to build/fuzz/artifacts/TARGET/, the
# log to build/fuzz/logs/. PLUMB_FUZZ_BUILD overrides the build folder.
set -euo pipefail

if [[ $# -lt 2 ]]; then
    echo "usage: tools/fuzz.sh TARGET SECONDS [libFuzzer flags...]" >&2
    echo "targets: scene_file gltf image bindings exr" >&2
    exit 2
fi
target=$1 seconds=$2
shift 2
case "$target" in
    scene_file|gltf|image|bindings|exr) ;;
    *) echo "tools/fuzz.sh: unknown target '$target' (scene_file gltf image bindings exr)" >&2
       exit 2 ;;
esac
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [[ "$seconds" -lt 1 ]]; then
    echo "tools/fuzz.sh: SECONDS must be a positive whole number, got '$seconds'" >&2
    exit 2
fi

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${PLUMB_FUZZ_BUILD:-$root/build/fuzz}
lock=()
command -v flock >/dev/null && lock=(flock /tmp/plumb-build.lock)

# ---- Build (clang, instrumented) ---------------------------------------------------------
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
    command -v clang++ >/dev/null || {
        echo "tools/fuzz.sh: clang++ not found (apt-get install -y clang)" >&2; exit 2; }
    generator=()
    command -v ninja >/dev/null && generator=(-G Ninja)
    CC=clang CXX=clang++ cmake -S "$root" -B "$build" "${generator[@]}" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLUMB_FUZZ=ON >/dev/null
fi
[[ -n "${FUZZ_NO_BUILD:-}" ]] ||
"${lock[@]}" cmake --build "$build" --target "fuzz_$target" -j2 >/dev/null || {
    echo "tools/fuzz.sh: building fuzz_$target failed:" >&2
    "${lock[@]}" cmake --build "$build" --target "fuzz_$target" -j1 2>&1 | tail -30 >&2
    exit 1; }
bin="$build/fuzz/fuzz_$target"

# ---- Run ----------------------------------------------------------------------------------
seeds="$root/fuzz/corpus/$target"
work="$build/corpus/$target"
artifacts="$build/artifacts/$target"
mkdir -p "$work" "$artifacts" "$build/logs"
log="$build/logs/$target-$(date +%Y%m%d-%H%M%S).log"
# -close_fd_mask=2: libFuzzer and the sanitizers report on a copy of stderr, since plumb
# points descriptor 2 at /dev/null while it decodes images (src/image/quiet_stderr.h).
flags=(-max_total_time="$seconds" -rss_limit_mb=3072 -malloc_limit_mb=2048 -timeout=20
       -close_fd_mask=2 -print_final_stats=1 -artifact_prefix="$artifacts/")
[[ -f "$root/fuzz/dict/$target.dict" ]] && flags+=(-dict="$root/fuzz/dict/$target.dict")
if [[ -n "${FUZZ_KEEP_GOING:-}" ]]; then
    flags+=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

marker=$(mktemp)
echo "fuzz_$target: ${seconds}s on one core; log $log"
set +e
/usr/bin/env time -f "cpu_seconds %U %S" "$bin" "${flags[@]}" "$@" "$work" "$seeds" \
    >"$log" 2>&1
status=$?
set -e

# ---- Summary ------------------------------------------------------------------------------
# libFuzzer's status lines: "#123 NEW cov: 456 ft: 789 corp: 10/2Kb ..."; -fork prints
# "#123: cov: 456 ft: 789 corp: 10 exec/s ...". The last one is where the run ended.
last=$(grep -E '^#[0-9]+:?[[:space:]]' "$log" | tail -1 || true)
field() { grep -oE "$1: [0-9]+" <<<"$2" | tail -1 | awk '{print $2}' || true; }
execs=$(field 'stat::number_of_executed_units' "$(cat "$log")")
[[ -z "$execs" ]] && execs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$last")
cov=$(field cov "$last")
ft=$(field ft "$last")
cpu=$(awk '/^cpu_seconds/ {printf "%.0f", $2 + $3}' "$log")
files=$(find "$work" -type f | wc -l)
bytes=$(du -sb "$work" | awk '{print $1}')
echo "executions: ${execs:-?}"
echo "coverage:   cov ${cov:-?}  ft ${ft:-?}"
echo "corpus:     $files inputs, $bytes bytes in $work (seeds: $seeds)"
echo "cpu time:   ${cpu:-?} s"
# crash-, oom-, timeout- and leak- files are findings; slow-unit- files (an input over 10 s)
# are listed, not counted.
crashes=$(find "$artifacts" -type f -newer "$marker" ! -name 'slow-unit-*' ! -name '*.min' | sort)
slow=$(find "$artifacts" -type f -newer "$marker" -name 'slow-unit-*' | sort)
rm -f "$marker"
if [[ -n "$crashes" ]]; then
    echo "crashes:    $(wc -l <<<"$crashes")"
    while read -r c; do
        echo "  $c"
        echo "    replay:   $bin -close_fd_mask=2 $c"
        echo "    minimise: $bin -close_fd_mask=2 -minimize_crash=1 -runs=20000 -exact_artifact_path=$c.min $c"
    done <<<"$crashes"
    grep -m3 -E 'ERROR: |runtime error|FINDING|PLUMB_CHECK|CHECK failed' "$log" | sed 's/^/    /' || true
else
    echo "crashes:    0"
fi
[[ -n "$slow" ]] && echo "slow units: $(wc -l <<<"$slow") (over 10 s each; not counted as crashes)"
exit $status
