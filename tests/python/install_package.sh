#!/usr/bin/env bash
# ctest fixture python.install: a venv under the build folder (seeing
# Debian's numpy, matplotlib and pytest) with the pinned test tools and the
# vkvr package installed exactly as `pip install ./python` installs it, only
# offline: every wheel comes from the folder scripts/setup.sh filled.
#   install_package.sh PYTHON VENV WHEELS SOURCE BUILD_DIR [COMPILER_LAUNCHER]
set -euo pipefail
python=$1 venv=$2 wheels=$3 source=$4 build_dir=$5 launcher=${6:-}
if [ ! -d "$wheels" ]; then
  echo "python.install: no $wheels; run scripts/setup.sh (it downloads the pinned wheels)" >&2
  exit 1
fi
[ -x "$venv/bin/python" ] || "$python" -m venv --system-site-packages "$venv"
pip=("$venv/bin/python" -m pip --disable-pip-version-check --no-input)
"${pip[@]}" install --quiet --no-index --find-links "$wheels" -r "$source/requirements-test.txt"
settings=(--config-settings=build-dir="$build_dir")
[ -n "$launcher" ] && settings+=(--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER="$launcher"
                                 --config-settings=cmake.define.CMAKE_C_COMPILER_LAUNCHER="$launcher")
# Two compile jobs: ctest runs other tests beside this one.
CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-2} \
  "${pip[@]}" install --no-index --find-links "$wheels" --force-reinstall --no-deps "${settings[@]}" "$source"
"$venv/bin/python" -c "import vkvr; print('installed', vkvr.__file__)"
