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
  python3-dev python3-venv python3-pip pybind11-dev python3-pybind11 python3-pytest python3-matplotlib
  chromium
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

# The Python tests' pinned tools (python/requirements-test.txt: scikit-build-core
# for `pip install ./python`, Playwright for the report's browser test, NVIDIA
# FLIP as a peer), downloaded once as wheels so that ctest installs them with
# no network. Skipped when the wheels of these exact pins are already there.
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
wheels=.python-wheels
pins=python/requirements-test.txt
if ! cmp -s "$pins" "$wheels/requirements-test.txt" 2>/dev/null; then
  rm -rf "$wheels.tmp"
  /usr/bin/python3 -m pip download --quiet --disable-pip-version-check --only-binary=:all: \
    --dest "$wheels.tmp" -r "$pins"
  cp "$pins" "$wheels.tmp/requirements-test.txt"
  rm -rf "$wheels"
  mv "$wheels.tmp" "$wheels"
fi
echo "vkvr setup: Python test wheels in $wheels"

# The reader tests' Python writers (pynrrd, nibabel: scripts/test-requirements.txt,
# pinned) in a venv over Debian's python3, so that VTK (python3-vtk9) is there
# too. tests/CMakeLists.txt points the tests at it (VKVR_TEST_PYTHON); they
# fail, naming this script, where it is missing. Rebuilt when the list changes.
venv=$root/.venv
requirements=$root/scripts/test-requirements.txt
if ! cmp -s "$requirements" "$venv/installed-requirements.txt"; then
  rm -rf "$venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/python3" -m pip install -q --disable-pip-version-check --no-deps -r "$requirements"
  cp "$requirements" "$venv/installed-requirements.txt"
fi
echo "vkvr setup: test venv $venv ($(grep -c '==' "$requirements") pinned packages)"
