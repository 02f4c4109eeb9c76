#!/usr/bin/env bash
# Installs OFS's build and test dependencies from Debian 12 packages (idempotent:
# packages already present are skipped; apt-get runs only when something is missing).
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git ccache
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libglm-dev libglfw3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgles-dev
  libimgui-dev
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
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
