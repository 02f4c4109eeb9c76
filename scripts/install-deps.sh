#!/usr/bin/env bash
# Installs OFS's build and test dependencies from Debian 12 packages (idempotent:
# packages already present are skipped; apt-get runs only when something is missing).
# OpenCASCADE 7.6 (STEP/IGES/BREP import): its CMake config names libtbb.so, which none of the
# libocct-*-dev packages pulls in, hence libtbb-dev; occt-misc holds the CAD files the tests read
# (/usr/share/opencascade/data) and OCCT's message texts.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git ccache clang libclang-rt-14-dev clang-format
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libglm-dev libglfw3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgles-dev
  libimgui-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-ocaf-dev libocct-data-exchange-dev libocct-visualization-dev libtbb-dev occt-misc
  libgtest-dev libgmock-dev libbenchmark-dev libfcl-dev
  xvfb xauth xdotool x11-apps
  gnuplot-nox
)
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The Khronos glTF-Validator (npm), used by the viewer's save test.
cd "$(dirname "$0")/.."
if [ ! -d tools/node_modules/gltf-validator ]; then
  echo "install-deps: npm install gltf-validator (tools/)"
  npm install --prefix tools --no-audit --no-fund --loglevel=error >/dev/null
fi
