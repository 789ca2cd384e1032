#!/bin/bash
# The alignment null check (issue 19) at 512 x 512: SPX's exact image with
# i.i.d. noise or smooth blobs added, 100 seeded trials each; prints, per
# null, how many trials show no class and the largest z of any class. The
# ctest suite runs the same test at the spec's 256 x 256. SPEC (default SPX)
# names another benchmark with a square window, e.g. a lattice's
# (tests/data/regression/blobs_raymarch.json) for its visibility-peak fields.
#   bash bench/alignment_null.sh BUILD [SIZE] [SPEC]
set -euo pipefail
build=${1:?usage: bench/alignment_null.sh BUILD [SIZE] [SPEC]}
size=${2:-512}
spec=${3:-}
echo "== machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $(git rev-parse --short HEAD)"
start=$(date +%s)
env VKVR_NULL_CHECK_SIZE=$size ${spec:+VKVR_NULL_CHECK_SPEC="$(realpath "$spec")"} "$build/tests/alignment_stage_test" --gtest_filter='*NoiseOrSmoothBlobsAddedToABenchmarkHaveNoClass*' |
  grep -E 'trials with no class|present, z|OK|FAILED'
echo "== ${spec:-specs/spx.json} ${size}x${size}: $(( $(date +%s) - start )) s; load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
