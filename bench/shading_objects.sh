#!/usr/bin/env bash
# What shading and objects cost (issue 20), in one command; bench/RESULTS.md
# holds the latest figures. Needs a Release build (bench targets included)
# and, for the VTK pair, Debian's python3-vtk9 and xvfb.
#
#   bash bench/shading_objects.sh [BUILD [ROUNDS]]        (default: build 3)
#   PARTS=raymarch bash bench/shading_objects.sh          (parts: pt raymarch)
#
# 1. PT with objects against VTK: bench/specs/spx_objects.json (SPX unshaded,
#    an opaque sphere and an opaque isosurface of the projected field, lit;
#    tools/vtk_render.py draws volumes unshaded, hence "shaded": false) at
#    512²: warm frames (bench/pt_bench against tools/vtk_time.py's
#    vtkProjectedTetrahedraMapper with polydata actors) and cold processes
#    (`vkvr render` against tools/vtk_render.py), alternating, medians
#    (bench/vtk_peer.py);
# 2. the shaded ray marcher: bench/specs/ironprot_lit.json (ironProt 68³,
#    phong, a headlight and a point light) against the unlit specs/ironprot.json,
#    alternating rounds of bench/raymarch_bench (first frame and one warm frame
#    each), under preset=vtk_gpu (step=1vox, gradient=central) at 512² and the
#    exact default (step=cells, analytic gradient, per-sample shading) at 256²
#    (the exact shaded march is ~50 s a frame at 512² on 2 llvmpipe cores);
#    and one cold `vkvr render` process of the lit spec per round, each way.
#    No VTK pair: tools/vtk_render.py refuses shaded volumes.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-3}
vkvr=$build/renderer/cmd/vkvr
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "== machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $(git rev-parse --short HEAD)"

parts=${PARTS:-pt raymarch}
part() { [[ " $parts " == *" $1 "* ]]; }

if part pt; then
echo "== 1a. PT with objects, warm frames, vkvr against VTK (512²)"
/usr/bin/python3 bench/vtk_peer.py --method pt --bench "$build/bench/pt_bench" --sizes 512 --rounds "$rounds" \
  bench/specs/spx_objects.json
echo "== 1b. PT with objects, cold processes, vkvr against VTK (512²)"
/usr/bin/python3 bench/vtk_peer.py --method pt --cold "$vkvr" --sizes 512 --rounds "$rounds" bench/specs/spx_objects.json
fi

if part raymarch; then
echo "== 2. shaded ray marcher: warm frames, lit against unlit (ironProt 68³), and cold processes"
march() {  # label size approx spec: appends "first_frame_ms frame_ms" to $tmp/label
  "$build/bench/raymarch_bench" --runs 1 --sizes "$2" ${3:+--approx "$3"} "$4" |
    python3 -c 'import json, sys; d = json.loads(sys.stdin.readline()); print(d["first_frame_ms"], d["frame_ms"])' >>"$tmp/$1"
}
cold() {  # label size approx spec: appends the process's wall ms to $tmp/label
  local start end
  start=$(date +%s%N)
  "$vkvr" render "$4" -o "$tmp/cold.exr" --method raymarch --width "$2" --height "$2" ${3:+--approx "$3"} >/dev/null
  end=$(date +%s%N)
  echo "$(((end - start) / 1000000))" >>"$tmp/$1"
}
cases=("unlit_vtk_gpu 512 preset=vtk_gpu specs/ironprot.json"
       "lit_vtk_gpu 512 preset=vtk_gpu bench/specs/ironprot_lit.json"
       "unlit_cells 256 - specs/ironprot.json"
       "lit_cells 256 - bench/specs/ironprot_lit.json")
for ((r = 0; r < rounds; ++r)); do
  for c in "${cases[@]}"; do
    read -r label size approx spec <<<"$c"
    [[ $approx == - ]] && approx=
    march "$label" "$size" "$approx" "$spec"
    if [[ $label == lit_* ]]; then cold "cold_$label" "$size" "$approx" "$spec"; fi
  done
  echo "  round $((r + 1)) of $rounds done" >&2
done
printf '%-14s %5s %14s %14s %14s (medians of %d rounds, ironProt, raymarch_bench --runs 1)\n' \
  case size first_frame_ms warm_frame_ms cold_process_ms "$rounds"
for c in "${cases[@]}"; do
  read -r label size _ _ <<<"$c"
  python3 - "$tmp" "$label" "$size" <<'PY'
import os, statistics, sys
tmp, label, size = sys.argv[1:]
rows = [list(map(float, l.split())) for l in open(os.path.join(tmp, label))]
cold = os.path.join(tmp, "cold_" + label)
cold = "%14.0f" % statistics.median(float(l) for l in open(cold)) if os.path.exists(cold) else "%14s" % "-"
print("%-14s %5s %14.1f %14.1f %s" % (label, size, statistics.median(r[0] for r in rows),
                                       statistics.median(r[1] for r in rows), cold))
PY
done
fi
echo "== load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
