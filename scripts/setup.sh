#!/usr/bin/env bash
# Installs every build and test dependency of vkvr from Debian 12 packages.
# Non-interactive and idempotent: packages already present are left alone.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-tools glslang-tools spirv-tools vulkan-validationlayers
  libglm-dev libopenexr-dev libopencv-dev libgtest-dev libgmock-dev
  nlohmann-json3-dev libcli11-dev libcerf-dev zlib1g-dev
  clang libclang-rt-14-dev
  python3-vtk9 python3-numpy xvfb xauth
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "vkvr setup: all ${#packages[@]} packages present"
