#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the figures need. Idempotent: it
# only calls apt-get when a package is missing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake git pkg-config python3
  libeigen3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  liboctomap-dev libdynamicedt3d-dev
  libprotobuf-dev protobuf-compiler
  libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  sumo sumo-tools
  python3-matplotlib
  pybind11-dev python3-dev python3-numpy python3-pytest
  clang libclang-rt-14-dev
  nodejs chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi

# npm: Debian's `npm` package on a plain Debian 12, but NodeSource's `nodejs` (installed on some
# machines instead of Debian's) ships npm itself and conflicts with Debian's npm package, so the
# package is installed only when the command is missing.
if ! command -v npm >/dev/null 2>&1; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-deps: installing npm"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq npm
fi

# The viewer's JavaScript dependencies (three.js, esbuild) from the npm registry, exactly as
# tools/viewer/package-lock.json pins them; the build bundles them (docs/viewer.md).
viewer="$(cd "$(dirname "$0")" && pwd)/viewer"
if [ ! -x "$viewer/node_modules/.bin/esbuild" ]; then
  echo "install-deps: npm ci in $viewer"
  (cd "$viewer" && npm ci --no-audit --no-fund)
fi
echo "install-deps: done"
