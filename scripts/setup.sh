#!/usr/bin/env bash
# Installs the Debian 12 packages aamopt builds with, only those missing, so a
# second call costs nothing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libopenmesh-dev libcgal-dev libdraco-dev draco libembree-dev libosd-dev
  libtbb-dev libeigen3-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libstb-dev libpng-dev libmeshoptimizer-dev libtinygltf-dev
  libbenchmark-dev libgtest-dev
  # header-only Boost (exact rationals in the filter tests; CGAL needs it too)
  libboost-dev
  # the fuzz target and its sanitizer replay
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
