#!/bin/bash
# Instructions per frame, thread by thread, of pt_bench binaries under
# callgrind: each binary runs --runs 2 and --runs 4 and the difference is
# halved, so start-up, loading and shader compilation cancel. Counts do not
# vary with the machine's load the way times do, so two builds compare to a
# few per mille where their frame times differ by noise (bench/RESULTS.md).
#
#   bench/callgrind_split.sh SIZE SPEC BINARY...
# prints, per binary, the M instructions per frame of the main thread (01),
# of lavapipe's queue thread (02: the vertex stage, triangle setup and
# binning), of all other threads together (the rasterizer, compute and vkvr's
# worker threads, whose numbers change between runs) and in total.
set -euo pipefail
size=$1 spec=$2
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
i=0
for bin in "$@"; do
  i=$((i + 1))
  for runs in 2 4; do
    valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$out/$i.$runs" \
      "$bin" --runs $runs --sizes "$size" "$spec" >"$out/$i.$runs.log" 2>&1 &
  done
  wait
done
i=0
for bin in "$@"; do
  i=$((i + 1))
  python3 - "$out" "$i" "$bin" <<'PY'
import glob, re, sys
out, i, name = sys.argv[1:]
def totals(runs):
    t = {}
    for f in glob.glob(f"{out}/{i}.{runs}-*"):
        with open(f) as fh:
            m = re.search(r"^(?:summary|totals): (\d+)", fh.read(), re.M)
        t[f.rsplit("-", 1)[1]] = int(m.group(1)) if m else 0
    return t
a, b = totals(2), totals(4)
per = {k: (b.get(k, 0) - a.get(k, 0)) / 2e6 for k in set(a) | set(b)}
main, queue = per.pop("01", 0), per.pop("02", 0)
rest = sum(per.values())
print(f"{name}: main {main:.0f}, queue {queue:.0f}, others {rest:.0f}, total {main + queue + rest:.0f} M instructions per frame")
PY
done
