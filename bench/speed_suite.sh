#!/usr/bin/env bash
# The speed suite of issues 22 and 23 in one command: vkvr against VTK on this
# machine, side by side, alternating, medians; bench/RESULTS.md holds the
# latest figures. Needs a Release build (bench targets included) and Debian's
# python3-vtk9 and xvfb.
#
#   bash bench/speed_suite.sh [BUILD [ROUNDS]]        (default: build 3)
#
# PARTS (default "startup cold warm exact study") runs some parts only, and
# SCENES (default: all of them below) the PT and exact parts on some specs, e.g.
#   PARTS="warm exact" SCENES="specs/spx.json bench/specs/spx_tf8.json" bash bench/speed_suite.sh
# The whole suite takes about an hour on a loaded 2-core machine.
#
# 1. start-up: five cold `vkvr render --method pt` processes of SPX at 256²
#    (wall, median) and one with --verbose, which names the parts;
# 2. projected tetrahedra, all exact, on the present scenes and on them with
#    8-point transfer functions (bench/specs/, bench/make_tf_specs.py), at 512²
#    and 1024²: cold (one process per image, spec in, EXR out; part "cold") and
#    warm (after one untimed frame; part "warm"), vkvr against VTK's
#    vtkProjectedTetrahedraMapper;
# 3. the exact integrator, cold, at 512², against VTK 9.1's ray caster with
#    the linear integrator, on the same meshes;
# 4. the main job's 14-variant study of SPX: its wall time, the sum of its
#    warm frames and of its first frames.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-3}
vkvr=$build/renderer/cmd/vkvr
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
present=(specs/spx.json specs/bluntfin.json specs/loxpost.json bench/ironprot.json)
many=(bench/specs/spx_tf8.json bench/specs/spx_tf8_persp.json bench/specs/bluntfin_tf8.json
      bench/specs/loxpost_tf8.json bench/specs/ironprot_tf8.json)
parts=${PARTS:-startup cold warm exact study}
read -r -a scenes <<<"${SCENES:-${present[*]} ${many[*]}}"
read -r -a exact_scenes <<<"${SCENES:-${present[*]} bench/specs/spx_tf8_persp.json}"
part() { [[ " $parts " == *" $1 "* ]]; }

echo "== machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $(git rev-parse --short HEAD)"

if part startup; then
echo "== 1. start-up: cold vkvr render --method pt, SPX 256^2"
/usr/bin/python3 - "$vkvr" "$tmp" <<'PY'
import statistics, subprocess, sys, time
vkvr, tmp = sys.argv[1:]
cmd = [vkvr, "render", "specs/spx.json", "-o", tmp + "/startup.exr", "--method", "pt"]
walls = []
for _ in range(5):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    walls.append(time.perf_counter() - start)
print("cold process wall s: median %.3f (%s)" % (statistics.median(walls), ", ".join("%.3f" % w for w in walls)))
PY
"$vkvr" render specs/spx.json -o "$tmp/startup.exr" --method pt --verbose
fi

if part cold; then
echo "== 2a. projected tetrahedra, all exact: cold processes, vkvr against VTK"
/usr/bin/python3 bench/vtk_peer.py --method pt --cold "$vkvr" --sizes 512 1024 --rounds "$rounds" "${scenes[@]}"
fi
if part warm; then
echo "== 2b. projected tetrahedra, all exact: warm frames, vkvr against VTK"
/usr/bin/python3 bench/vtk_peer.py --method pt --bench "$build/bench/pt_bench" --sizes 512 1024 --rounds "$rounds" \
  "${scenes[@]}"
fi

if part exact; then
echo "== 3. exact integrator, cold, against VTK's ray caster (linear integrator)"
/usr/bin/python3 bench/vtk_peer.py --method exact --cold "$vkvr" --sizes 512 --rounds "$rounds" "${exact_scenes[@]}"
fi

if part study; then
echo "== 4. the main job's study of SPX (14 variants)"
start=$(date +%s.%N)
"$vkvr" study specs/spx.json --sweep integration=exact,psi:16,psi:64,preint:64,average,gouraud \
  --sweep tf=pre --sweep interp=screen --sweep framebuffer=rgba16f,rgba8 --sweep opacity=linear \
  --sweep sort=centroid,none --sweep preset=vtk --out "$tmp/study" >/dev/null
end=$(date +%s.%N)
/usr/bin/python3 - "$tmp/study/table.json" "$start" "$end" <<'PY'
import json, sys
table = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
warm = sum(v["frame_ms"] for v in table["variants"]) / 1e3
first = sum(v["first_frame_ms"] for v in table["variants"]) / 1e3
n = len(table["variants"])
print("study: %d variants, wall %.2f s; sum of warm frames %.3f s, of first frames %.3f s (%.2fx the warm); "
      "exact benchmark %.2f s; wall / sum of warm frames %.1f" % (n, wall, warm, first, first / warm,
      table["benchmark_seconds"], wall / warm))
parts = {k: sum(v[k] for v in table["variants"]) / 1e3 for k in ("render_ms", "compare_ms", "output_ms")}
print("  wall split: exact benchmark %.2f s, variants' frames %.2f s, comparisons %.2f s, writing %.2f s, "
      "rest %.2f s" % (table["benchmark_seconds"], parts["render_ms"], parts["compare_ms"], parts["output_ms"],
                       wall - table["benchmark_seconds"] - sum(parts.values())))
for v in table["variants"]:
    print("  %-24s first %8.1f ms  warm %7.1f ms  all frames %7.1f ms  compare %6.1f ms  write %6.1f ms" % (
        v["key"] + "=" + v["value"], v["first_frame_ms"], v["frame_ms"], v["render_ms"], v["compare_ms"],
        v["output_ms"]))
PY
fi
echo "== load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
