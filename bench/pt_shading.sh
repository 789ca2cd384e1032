#!/usr/bin/env bash
# What lighting costs a projected-tetrahedra frame, and whether unlit frames
# kept their speed (issue 20): warm SPX frames at 512², unlit (specs/spx.json)
# and lit (tests/data/regression/spx_lit.json: phong, a headlight and a
# directional light), alternating, ROUNDS rounds of bench/pt_bench --runs 5;
# the medians of the per-round medians. With OLD_PT_BENCH (a pt_bench built
# from an earlier commit), its unlit frames alternate with this build's.
#
#   bash bench/pt_shading.sh [BUILD [ROUNDS]]      (default: build 5)
#   OLD_PT_BENCH=/tmp/old/pt_bench bash bench/pt_shading.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-5}
bench=$build/bench/pt_bench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # label pt_bench spec: appends "frame_ms cpu_ms raster_ms" to $tmp/label
  "$2" --runs 5 --sizes 512 "$3" | awk -v out="$tmp/$1" '$2 == 512 { print $4, $5, $9 >> out }'
}
for ((r = 0; r < rounds; ++r)); do
  run unlit "$bench" specs/spx.json
  run lit "$bench" tests/data/regression/spx_lit.json
  if [[ -n "${OLD_PT_BENCH:-}" ]]; then run unlit_old "$OLD_PT_BENCH" specs/spx.json; fi
done
echo "$("$bench" --runs 1 --sizes 8 specs/spx.json | head -1); load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-10s %8s %8s %10s (medians of %d rounds, SPX 512², warm)\n' case frame_ms cpu_ms raster_ms "$rounds"
for label in unlit_old unlit lit; do
  [[ -f $tmp/$label ]] || continue
  python3 - "$tmp/$label" "$label" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
print("%-10s %8.1f %8.1f %10.1f" % (sys.argv[2], *(statistics.median(r[i] for r in rows) for i in range(3))))
PY
done
