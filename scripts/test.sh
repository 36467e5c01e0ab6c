#!/usr/bin/env bash
# The test command: installs what is missing, builds Release and an ASan+UBSan Debug build, and
# runs every test of both through ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/bootstrap.sh"

# The tests' numerics are small matrices on one thread: OpenBLAS's worker threads would only spin
# at each process's start and take the other core from the parallel test (a third of the CPU time
# of the CLI bad-input table under ASan).
export OPENBLAS_NUM_THREADS=1

# Release: the libraries, the command, the Python package, examples, docs checks and tests. The
# benchmark executables are built and run by scripts/benchmarks.sh (their 90 s of CPU time do not
# fit the CI budget beside the two suites).
bash "$here/scripts/build.sh" "$here/build/release" Release -DHYSIM_BUILD_BENCHMARKS=OFF
ctest --test-dir "$here/build/release" --output-on-failure -j "$(nproc)"

# Sanitizers: the suite again with ASan and UBSan (leaks included), exactly what
# `ctest --preset sanitize` runs: every test but package_consumer, whose consumer project is built
# without the sanitizers and so cannot link the instrumented libraries (the release run above
# covers it). The allocation tests cannot count under ASan, which owns malloc: ctest lists them
# as skipped, not passed. The examples run in the Release suite (the library code they call is the
# suite's), and the compile-error tests test the compiler, so neither is built here.
bash "$here/scripts/build.sh" "$here/build/sanitize" Debug -DHYSIM_SANITIZE=ON -DHYSIM_BUILD_BENCHMARKS=OFF -DHYSIM_BUILD_EXAMPLES=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$here/build/sanitize" --output-on-failure -j "$(nproc)" -E '^package_consumer$'
