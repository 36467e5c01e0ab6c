#!/usr/bin/env bash
# hysim's Moreau–Jean step against Siconos' MoreauJeanOSI on the same models in the same run, and
# its complementarity step against Siconos' EulerMoreauOSI on the diode bridge:
#   scripts/impact_siconos.sh [--cpu C] [--build DIR] [-- benchmark options]
# Needs Debian's libsiconos-kernel-dev (apt-get install libsiconos-kernel-dev). Configures DIR
# (default build/siconos; a Release tree) with -DHYSIM_BUILD_BENCHMARKS=ON
# -DHYSIM_BENCHMARK_SICONOS=ON, builds only impact_siconos_benchmark and runs it pinned to core C
# (default the last one) with taskset when available, OpenBLAS (under Siconos) on one thread.
# Benchmark options: --reps R (default 5), --ball-steps S, --cradle-steps S (default 10000 each),
# --balls 8,16,32,64, --circuit-steps S (default 10000). Prints one line per model (median ns/step of hysim and Siconos, the ratios,
# the final-state differences) and exits 1 if the two did not compute the same thing.
set -euo pipefail
cpu=""
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build/siconos"
while (($#)); do
  case "$1" in
    --cpu) cpu=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) break ;;
  esac
done
if [[ ! -f /usr/include/siconos/kernel/SiconosKernel.hpp ]]; then
  echo "impact_siconos.sh: Siconos is not installed: apt-get install libsiconos-kernel-dev" >&2
  exit 2
fi
if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYSIM_BUILD_BENCHMARKS=ON -DHYSIM_BENCHMARK_SICONOS=ON
else
  cmake "$build" -DHYSIM_BUILD_BENCHMARKS=ON -DHYSIM_BENCHMARK_SICONOS=ON > /dev/null
fi
if ! grep -q '^CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt"; then
  echo "warning: $build is not a Release tree; timings will not mean much" >&2
fi
cmake --build "$build" --target impact_siconos_benchmark

pin=()
if command -v taskset > /dev/null; then
  [[ -z $cpu ]] && cpu=$(($(nproc) - 1))
  pin=(taskset -c "$cpu")
  echo "pinned to core $cpu"
else
  echo "taskset not found: not pinned"
fi
echo "Siconos: $(dpkg-query -W -f='${Package} ${Version}' libsiconos-kernel-dev 2>/dev/null || echo 'version unknown')"
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "${pin[@]}" "$build/benchmarks/impact_siconos_benchmark" "$@"
