#!/usr/bin/env bash
# The real renders of docs/alignment.md ("Real renders"), in one command:
# renders every case at SIZE x SIZE (vkvr's exact integrator as the benchmark;
# vkvr's projected tetrahedra with one approximation each; VTK 9.1's
# projected tetrahedra and ray caster where python3-vtk9 and Xvfb are there),
# compares each with `harness compare --spec --json`, times the alignment
# stage with bench/alignment_bench, and prints one markdown table row per case.
#
#   [RUNS=3] bash bench/alignment_cases.sh [BUILD_DIR] [OUT_DIR] [SIZE]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$(realpath "${1:-$here/build}")"
out="${2:-/tmp/vkvr_alignment_cases}"
size="${3:-512}"
runs="${RUNS:-3}"  # alignment_bench runs per case (the median is printed)
mkdir -p "$out"
vkvr="$build/renderer/vkvr"
[ -x "$vkvr" ] || vkvr="$(find "$build" -maxdepth 3 -type f -name vkvr -perm -u+x | head -1)"
harness="$(find "$build" -maxdepth 3 -type f -name harness -perm -u+x | head -1)"
bench="$build/bench/alignment_bench"

# spec-name spec-file
declare -A specs=(
  [spx]="$here/specs/spx.json"
  [bluntfin]="$here/specs/bluntfin.json"
  [cube]="$here/tests/data/alignment/gaussian_cube.json"
  [notched]="$here/tests/data/alignment/tetramesh_notched.json"
)
# spec-name renderer approximation ("-" for none)
cases=(
  "spx pt -" "spx pt integration=gouraud" "spx pt integration=average" "spx pt sort=centroid" "spx pt tf=pre"
  "bluntfin pt -" "bluntfin pt integration=gouraud" "bluntfin pt integration=average"
  "cube pt -" "cube pt integration=gouraud" "cube pt tf=pre" "cube vtk projected" "cube vtk raycast"
  "notched pt -" "notched pt sort=centroid"
)

render() {  # name spec renderer approx -> prints the image path
  local name=$1 spec=$2 renderer=$3 approx=$4 file
  file="$out/${name}_${renderer}_${approx//[^a-z0-9]/_}_${size}.exr"
  if [ ! -f "$file" ]; then
    if [ "$renderer" = vtk ]; then
      local integrator=()
      [ "$approx" = raycast ] && integrator=(--integrator linear)
      # At the spec's own size (gaussian_cube.json: 512 x 512).
      VKVR_CLI="$vkvr" /usr/bin/python3 "$here/tools/vtk_render.py" "$spec" -o "$file" --mapper "$approx" \
        "${integrator[@]}" >&2 || return 1
    else
      local method=pt a=()
      [ "$renderer" = exact ] && method=exact
      [ "$approx" != - ] && a=(--approx "$approx")
      "$vkvr" render "$spec" -o "$file" --method "$method" --width "$size" --height "$size" "${a[@]}" >&2
    fi
  fi
  echo "$file"
}

echo "| case | label | classes present (p = 1 − confidence, share of Σ\|SD\|) | grid z | tf z | view z | background z | RMS(SD)/RMS(B) | dominant | stage s |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for c in "${cases[@]}"; do
  read -r name renderer approx <<<"$c"
  spec="${specs[$name]}"
  exact="$(render "$name" "$spec" exact -)"
  image="$(render "$name" "$spec" "$renderer" "$approx")" || { echo "| $name $renderer $approx | (could not render) |"; continue; }
  json="${image%.exr}.json"
  "$harness" compare "$image" "$exact" --spec "$spec" --json "$json" >/dev/null || [ $? -eq 1 ]
  stage="$("$bench" "$image" "$exact" "$spec" --runs "$runs" | sed -n 's/^alignment stage: median \([0-9.]*\) s wall.*/\1/p')"
  label="$name $renderer ${approx/-/(all exact)}"
  [ "$renderer" = pt ] && [ "$approx" = - ] && label="$name all exact (PT)"
  /usr/bin/python3 - "$json" "$label" "$stage" <<'EOF'
import json, math, sys
j = json.load(open(sys.argv[1]))
ch = j["channels"]["combined"]
a = ch["structured"]["alignment"]
e = a["evidence"]
# p = 1 - confidence, from the class's z (confidence rounds to 1 in a double).
p = lambda z: 0.5 * math.erfc(z / math.sqrt(2))
classes = ", ".join("%s (p %.0e, share %.3f)" % (c["label"], p(e[c["label"]]["z"]), c["share"]) for c in a["classes"]) or "–"
z = lambda k: "%.1f" % e[k]["z"]
rms = a["relative_rms"]
print("| %s | **%s** | %s | %s | %s | %s | %s | %s | %s | %s |" % (sys.argv[2], a["label"], classes, z("grid"), z("tf"),
      z("view"), z("background"), "%.1e" % rms if rms is not None else "–", ch["dominant"], sys.argv[3]))
EOF
done
