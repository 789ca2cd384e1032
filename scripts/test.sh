#!/usr/bin/env bash
# Builds vkvr and runs every test through ctest (the README's second command;
# .ci/run runs exactly this), then the reliability stages (docs/reliability.md):
#   1. Release build (gcc), every test (arguments go to this ctest);
#   2. clang ASan+UBSan build in build-asan, the unit tests under the
#      sanitizers (any report fails the test: -fno-sanitize-recover, halt_on_error);
#   3. every libFuzzer target for VKVR_FUZZ_SECONDS (default 30) each.
# VKVR_SKIP_SANITIZE=1 stops after stage 1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
[ "${VKVR_SKIP_SANITIZE:-0}" = 1 ] && exit 0

CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVKVR_SANITIZE=ON -DVKVR_FUZZ=ON -DVKVR_FUZZ_SECONDS="${VKVR_FUZZ_SECONDS:-30}"
cmake --build build-asan -j"$jobs"
# Under the sanitizers: every unit test except unit_tools (Python + VTK: none
# of our C++ runs in it beyond the vkvr CLI, which the other areas cover).
# The Vulkan loader dlcloses the (uninstrumented) lavapipe driver at exit, which
# turns the driver's still-referenced allocations into "leaks" from an unknown
# module; preloading the driver keeps it mapped, so they stay reachable (and
# attributable: tests/reliability/lsan_suppressions.txt names Mesa/LLVM/loader
# libraries only, never our code).
lvp=$(ls /usr/lib/*/libvulkan_lvp.so 2>/dev/null | head -n 1 || true)
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/reliability/lsan_suppressions.txt:print_suppressions=0
# The real-render acceptance cases (512² renders classified end to end, 20-40 s
# each under the sanitizers) run in stage 1 only: the unit tests here run the
# same renderers, harness compare and alignment stage at small sizes.
LD_PRELOAD=$lvp ctest --test-dir build-asan --output-on-failure -j"$jobs" -L unit -LE unit_tools \
  -E '^(RealRenders|RaymarchClassification)\.'
ctest --test-dir build-asan --output-on-failure -j"$jobs" -L '^fuzz$'
