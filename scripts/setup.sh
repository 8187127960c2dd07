#!/usr/bin/env bash
# Installs the Debian 12 packages aamopt builds with, only those missing, so a
# second call costs nothing, then the web suite's npm packages (tests/web,
# from its lock file) when they are missing or older than the lock file.
# Run as root (or with sudo available).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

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
  # the web suite (tests/web): a headless Chromium for three.js (WebGL on
  # SwiftShader, no GPU needed); Node.js and npm below
  chromium-headless-shell
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js (the web suite's validator and puppeteer) and npm from Debian only
# where there are none: a Node.js from elsewhere (such as NodeSource's nodejs
# package, which brings its own npm and conflicts with Debian's) is kept.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]} > 0)); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# tests/web's packages, exactly as package-lock.json pins them. npm writes
# node_modules/.package-lock.json when an install completes: a node_modules
# without it, or older than the lock file, is incomplete or stale.
web="$root/tests/web"
if [ ! -f "$web/node_modules/.package-lock.json" ] ||
   [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in tests/web" >&2
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
