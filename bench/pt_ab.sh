#!/usr/bin/env bash
# Two builds' warm PT frames side by side: ROUNDS alternating rounds of
# `pt_bench --runs 1 --sizes SIZE SPEC` (one warm-up frame, one timed) per
# binary, then each binary's median frame and rasterization time.
#
#   bash bench/pt_ab.sh ROUNDS SIZE SPEC PT_BENCH...
set -euo pipefail
rounds=$1 size=$2 spec=$3
shift 3
for _ in $(seq "$rounds"); do
  for bin in "$@"; do
    echo "$bin $("$bin" --runs 1 --sizes "$size" "$spec" | awk '$1 != "device:" && $1 != "spec" && $1 !~ /^\(/ {print; exit}')"
  done
done | python3 -c '
import collections, statistics, sys
frame, raster = collections.defaultdict(list), collections.defaultdict(list)
for line in sys.stdin:
    f = line.split()  # binary, then pt_bench columns: spec size tets frame_ms cpu_ms tets/s sort classify raster ...
    frame[f[0]].append(float(f[4]))
    raster[f[0]].append(float(f[9]))
for b in frame:
    print("%s: frame median %.1f ms (%s), raster median %.1f ms" % (b, statistics.median(frame[b]),
          " ".join("%.0f" % x for x in frame[b]), statistics.median(raster[b])))
'
