#!/usr/bin/env bash
# tools/check_format.sh: every C++ source of the repository is as clang-format writes it
# (.clang-format: 100 columns). Prints each file that differs with the first lines of its
# diff and exits 1; exit 0 when all match. Run by ctest (Format.SourcesAreClangFormatted);
# fix with: git ls-files '*.h' '*.cpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format || command -v clang-format-14 || true)
[[ -n $cf ]] || { echo "check_format: clang-format not found (Debian: apt-get install clang-format)" >&2; exit 1; }
mapfile -t files < <(find materials integrators src tests tools fuzz -name '*.h' -o -name '*.cpp' | sort)
bad=0
for f in "${files[@]}"; do
    if ! diff -q "$f" <("$cf" --style=file "$f") >/dev/null; then
        echo "check_format: $f is not clang-formatted; diff against clang-format's output:"
        diff "$f" <("$cf" --style=file "$f") | head -8 || true
        bad=$((bad + 1))
    fi
done
if ((bad)); then
    echo "check_format: $bad of ${#files[@]} files differ (fix: clang-format -i FILE)"
    exit 1
fi
echo "check_format: ${#files[@]} files clang-formatted"
