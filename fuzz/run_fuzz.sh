#!/usr/bin/env bash
# run_fuzz.sh FUZZER SECONDS WORKDIR SEED_GLOB...
# Runs one libFuzzer target for SECONDS on a fresh corpus seeded from the
# files matching the globs (each cut to the first 64 KiB, the -max_len), and
# prints the execution count. Exits non-zero on any crash, leak, timeout or
# out-of-memory (libFuzzer's own exit status); the input is kept in
# WORKDIR/artifacts/ for a regression test.
set -uo pipefail
fuzzer=$1 seconds=$2 work=$3
shift 3
name=$(basename "$fuzzer")
corpus=$work/corpus/$name
mkdir -p "$corpus" "$work/artifacts"
n=0
for pattern in "$@"; do
  for f in $pattern; do
    [ -f "$f" ] || continue
    head -c 65536 "$f" > "$corpus/seed-$n-$(basename "$f")"
    n=$((n + 1))
  done
done
echo "$name: $n seed files, $seconds s"
"$fuzzer" "$corpus" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
  -seed=1 -print_final_stats=1 -artifact_prefix="$work/artifacts/$name-" 2>&1 | tee "$work/$name.log" | tail -n 25
status=${PIPESTATUS[0]}
grep -E "^stat::number_of_executed_units" "$work/$name.log" | sed "s/^/$name: /"
exit "$status"
