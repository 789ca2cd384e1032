#!/usr/bin/env bash
# ctest fixture python.install: a venv under the build folder (seeing
# Debian's numpy, matplotlib and pytest) with the pinned test tools and the
# vkvr package installed exactly as `pip install ./python` installs it, only
# offline: every wheel comes from the folder scripts/setup.sh filled.
#   install_package.sh PYTHON VENV WHEELS SOURCE BUILD_DIR VKVR_BUILD [COMPILER_LAUNCHER]
# VKVR_BUILD: the vkvr build whose libraries vkvr._core links (VKVR_BUILD_DIR).
set -euo pipefail
python=$1 venv=$2 wheels=$3 source=$4 build_dir=$5 vkvr_build=$6 launcher=${7:-}
if [ ! -d "$wheels" ]; then
  echo "python.install: no $wheels; run scripts/setup.sh (it downloads the pinned wheels)" >&2
  exit 1
fi
[ -x "$venv/bin/python" ] || "$python" -m venv --system-site-packages "$venv"
pip=("$venv/bin/python" -m pip --disable-pip-version-check --no-input)
"${pip[@]}" install --quiet --no-index --find-links "$wheels" -r "$source/requirements-test.txt"
settings=(--config-settings=build-dir="$build_dir" --config-settings=cmake.define.VKVR_BUILD_DIR="$vkvr_build")
[ -n "$launcher" ] && settings+=(--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER="$launcher"
                                 --config-settings=cmake.define.CMAKE_C_COMPILER_LAUNCHER="$launcher")
"${pip[@]}" install --no-index --find-links "$wheels" --force-reinstall --no-deps "${settings[@]}" "$source"
"$venv/bin/python" -c "import vkvr; print('installed', vkvr.__file__)"
