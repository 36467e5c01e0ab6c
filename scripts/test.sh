#!/usr/bin/env bash
# The test command: installs what is missing, builds Release and an ASan+UBSan Debug build, and
# runs every test of both through ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/bootstrap.sh"

bash "$here/scripts/build.sh" "$here/build/release" Release
ctest --test-dir "$here/build/release" --output-on-failure -j "$(nproc)"

# Sanitizers: the suite again with ASan and UBSan (leaks included), exactly what
# `ctest --preset sanitize` runs: every test but package_consumer, whose consumer project is built
# without the sanitizers and so cannot link the instrumented libraries (the release run above
# covers it). The allocation tests cannot count under ASan, which owns malloc: ctest lists them
# as skipped, not passed.
bash "$here/scripts/build.sh" "$here/build/sanitize" Debug -DHYSIM_SANITIZE=ON -DHYSIM_BUILD_BENCHMARKS=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$here/build/sanitize" --output-on-failure -j "$(nproc)" -E '^package_consumer$'
