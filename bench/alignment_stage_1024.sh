#!/usr/bin/env bash
# Issue 19's time target in one command: the alignment stage (alignComparison,
# as `harness compare --spec` runs it) at 1024 x 1024 on a 257,250-tet mesh
# (the Gaussian field of tests/data/alignment/gaussian_cube.json on a 35^3
# cube lattice, make_gaussian_cube.py 36), vkvr PT integration=gouraud against
# the exact integrator. Renders once into OUT_DIR (about a minute), then
# prints alignment_bench's median wall and CPU time of RUNS runs. With
# CALLGRIND=1 it also counts the stage's instructions on one thread (pinned
# to one core with taskset, so that OpenCV's TBB pool has one thread and
# callgrind's --toggle-collect, which is per thread, sees all the work; a few
# minutes): the figure to compare builds by on a shared machine
# (docs/alignment.md, "Time").
#
#   [RUNS=5] [CALLGRIND=1] bash bench/alignment_stage_1024.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$(realpath "${1:-$here/build}")"
out="${2:-/tmp/vkvr_alignment_1024}"
runs="${RUNS:-5}"
mkdir -p "$out"
vkvr="$build/renderer/vkvr"
[ -x "$vkvr" ] || vkvr="$(find "$build" -maxdepth 3 -type f -name vkvr -perm -u+x | head -1)"
bench="$build/bench/alignment_bench"
if [ ! -f "$out/gaussian_cube.vtk" ]; then
  python3 "$here/tests/data/alignment/make_gaussian_cube.py" 36 "$out/gaussian_cube.vtk.tmp"
  mv "$out/gaussian_cube.vtk.tmp" "$out/gaussian_cube.vtk"
fi
python3 - "$here/tests/data/alignment/gaussian_cube.json" "$out/gaussian_cube.json" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["image"]["width"] = spec["image"]["height"] = 1024
json.dump(spec, open(sys.argv[2], "w"), indent=2)
PY
cd "$out"
[ -f exact.exr ] || "$vkvr" render gaussian_cube.json -o exact.exr --method exact
[ -f gouraud.exr ] || "$vkvr" render gaussian_cube.json -o gouraud.exr --method pt --approx integration=gouraud
"$bench" gouraud.exr exact.exr gaussian_cube.json --runs "$runs"
if [ "${CALLGRIND:-0}" = 1 ]; then
  taskset -c 0 valgrind --tool=callgrind --toggle-collect='vkvr::harness::alignComparison*' \
    --callgrind-out-file="$out/callgrind.out" "$bench" gouraud.exr exact.exr gaussian_cube.json --runs 1 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\)/alignment stage (alignComparison), one thread: \1 instructions/p'
fi
