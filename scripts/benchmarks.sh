#!/usr/bin/env bash
# Runs every benchmark executable and collects JSON + PNGs in one directory:
#   scripts/benchmarks.sh [--quick] [build-dir] [out-dir]        (defaults: build/release, <build-dir>/bench-out)
# Builds the Release tree first if needed. Prints one line per configuration. The full run takes
# a few minutes on 2 cores; --quick is a smoke run (seconds). Timings are CPU-time medians of the
# same run: on a shared machine compare ratios within one run, not figures across runs.
set -euo pipefail
quick=0
args=()
for a in "$@"; do
  case "$a" in
    --quick) quick=1 ;;
    -h|--help) sed -n 2,6p "$0"; exit 0 ;;
    *) args+=("$a") ;;
  esac
done
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${args[0]:-$root/build/release}"
out="${args[1]:-$build/bench-out}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# The benchmarks are an option of the build (off in the test command's tree, scripts/test.sh): on here.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYSIM_BUILD_BENCHMARKS=ON
else
  cmake -S "$root" -B "$build" -DHYSIM_BUILD_BENCHMARKS=ON > /dev/null
fi
if ! grep -q '^CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt"; then
  echo "warning: $build is not a Release tree; timings will not mean much" >&2
fi
targets=(work_precision impact_work_precision chain_scaling fe_beam_scaling circle_certificate observer_step_benchmark moreau_benchmark cvode_twin_benchmark event_driven_benchmark contact_step_benchmark)
cmake --build "$build" -j2 --target "${targets[@]}"
bin="$build/benchmarks"
start=$(date +%s)

if [ $quick = 1 ]; then
  gb=(--benchmark_repetitions=1 --benchmark_min_time=0.01)
  wp=(--quick)
else
  gb=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
  wp=(--reps 3 --budget 20)
fi

echo "== work_precision"
"$bin/work_precision" "${wp[@]}" --out "$out"
echo "== impact_work_precision"
"$bin/impact_work_precision" $([ $quick = 1 ] && echo --quick) --out "$out"
echo "== chain_scaling"
"$bin/chain_scaling" $([ $quick = 1 ] && echo --quick) --out "$out"
echo "== fe_beam_scaling"
"$bin/fe_beam_scaling" $([ $quick = 1 ] && echo --quick) --out "$out"
echo "== circle_certificate"
"$bin/circle_certificate" $([ $quick = 1 ] && echo --quick) | tee "$out/circle_certificate.txt"
for b in observer_step_benchmark moreau_benchmark cvode_twin_benchmark event_driven_benchmark contact_step_benchmark; do
  echo "== $b"
  # One summary line per configuration: the median row (or the single row of a quick run).
  "$bin/$b" "${gb[@]}" --benchmark_out="$out/$b.json" --benchmark_out_format=json 2>/dev/null |
    { if [ $quick = 1 ]; then grep -E '^[a-z_]+' | grep -v '^Run on\|^Load' ; else grep -E '_median '; fi; } || true
done
if [ -f "$build/python/hysim/__init__.py" ] || cmake --build "$build" -j2 --target hysim_python > /dev/null 2>&1; then
  echo "== python_callables"
  PYTHONPATH="$build/python" /usr/bin/python3 "$root/benchmarks/python_callables.py" --reps $([ $quick = 1 ] && echo 1 || echo 7) \
    $([ $quick = 1 ] && echo "--t-end 100") --json "$out/python_callables.json"
fi
echo "machine: $(uname -srm), $(nproc) cores; total $(( $(date +%s) - start )) s; results in $out"
