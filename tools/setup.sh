#!/usr/bin/env bash
# Installs plumb's build and test dependencies from Debian 12 packages, only those missing.
# Usage: tools/setup.sh [--with-chromium]   (root, or sudo available)
#   --with-chromium  also headless Chromium (Debian's chromium), for the report screenshot
#                    test (tests/compare_test.cpp). Best effort: when it cannot be
#                    installed, one warning line and the rest goes on (the test skips).
set -euo pipefail
pkgs=(cmake g++ make pkg-config ninja-build
      libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
      libglm-dev libtinygltf-dev libopencolorio-dev libtbb-dev
      libegl-dev libgl1-mesa-dri libegl-mesa0 libepoxy-dev
      libcli11-dev nlohmann-json3-dev libgtest-dev python3 clang-format
      apitrace apitrace-tracers xvfb libglfw3-dev)
optional=()
[[ "${1:-}" == "--with-chromium" ]] && optional+=(chromium)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=() missingOptional=()
for p in "${pkgs[@]}"; do installed "$p" || missing+=("$p"); done
for p in "${optional[@]}"; do installed "$p" || missingOptional+=("$p"); done
if ((${#missing[@]} + ${#missingOptional[@]} == 0)); then
    echo "setup: all $((${#pkgs[@]} + ${#optional[@]})) packages present"
    exit 0
fi
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
# A fresh machine has no package lists; refresh them (once) when a candidate is unknown.
refreshed=0
refresh() {
    if ((refreshed == 0)) && ! apt-cache policy "$1" 2>/dev/null | grep -q "Candidate: [0-9]"; then
        $sudo apt-get update -qq
        refreshed=1
    fi
}
if ((${#missing[@]} > 0)); then
    echo "setup: installing ${missing[*]}"
    refresh "${missing[0]}"
    $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if ((${#missingOptional[@]} > 0)); then
    echo "setup: installing ${missingOptional[*]} (optional)"
    if ! { refresh "${missingOptional[0]}" &&
           $sudo apt-get install -y -qq --no-install-recommends "${missingOptional[@]}"; } \
           >/dev/null 2>&1; then
        echo "setup: warning: could not install ${missingOptional[*]}; the tests that need it will skip"
    fi
fi
echo "setup: done"
