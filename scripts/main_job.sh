#!/usr/bin/env bash
# The main job on the bundled default data (SPX): set up, build, render the
# exact benchmark image and a projected-tetrahedra image, compare them with
# the harness, run the approximation study, and print where the reports are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"

out=out/main
mkdir -p "$out"
vkvr=build/renderer/cmd/vkvr
harness=build/harness/harness

echo "== exact benchmark image of SPX"
$vkvr render specs/spx.json -o "$out/spx_exact.exr" --method exact --png "$out/spx_exact.png"
echo "== projected-tetrahedra image of SPX (all-exact settings)"
$vkvr render specs/spx.json -o "$out/spx_pt.exr" --method pt --png "$out/spx_pt.png"
echo "== harness: PT against the benchmark"
$harness compare "$out/spx_pt.exr" "$out/spx_exact.exr" --spec specs/spx.json \
  --json "$out/compare.json" --report "$out/report"
echo "== approximation study on SPX"
$vkvr study specs/spx.json --sweep integration=exact,psi:16,psi:64,preint:64,average,gouraud \
  --sweep tf=pre --sweep interp=screen --sweep framebuffer=rgba16f,rgba8 --sweep opacity=linear \
  --sweep sort=centroid,none --sweep preset=vtk --out "$out/study"
echo "harness report: $(realpath "$out/report/index.html")"
