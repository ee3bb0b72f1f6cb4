#!/usr/bin/env bash
# Installs plumb's build and test dependencies from Debian 12 packages, only those missing.
# Usage: tools/setup.sh [--with-chromium]   (root, or sudo available)
set -euo pipefail
pkgs=(cmake g++ make pkg-config ninja-build
      libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
      libglm-dev libtinygltf-dev libopencolorio-dev libtbb-dev
      libegl-dev libgl1-mesa-dri libegl-mesa0 libepoxy-dev
      libcli11-dev nlohmann-json3-dev libgtest-dev)
[[ "${1:-}" == "--with-chromium" ]] && pkgs+=(chromium)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
    echo "setup: all ${#pkgs[@]} packages present"
    exit 0
fi
echo "setup: installing ${missing[*]}"
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
# A fresh machine has no package lists; refresh them when a candidate is unknown.
if ! apt-cache policy "${missing[0]}" 2>/dev/null | grep -q "Candidate: [0-9]"; then
    $sudo apt-get update -qq
fi
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
