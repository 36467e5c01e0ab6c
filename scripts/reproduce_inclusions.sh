#!/usr/bin/env bash
# The figures of issue 3 (differential inclusions) with a built tree:
#   reproduce_inclusions.sh <build-dir> <output-dir>
set -euo pipefail
build=$1
out=$2
mkdir -p "$out"
hysim="$build/apps/hysim"

echo "== Law (18) with Table I: most negative slope, and the paper's m = -0.02"
"$hysim" monotonicity doris2008
"$hysim" monotonicity doris2008 --m -0.02

echo "== Belt friction (Leine et al. 1998): both paradigms"
"$hysim" simulate belt-friction --solver moreau --h 1e-3 --t-end 20 --out "$out/belt_moreau.csv" \
  --events-out "$out/belt_moreau_events.csv" --json > "$out/belt_moreau.json"
"$hysim" simulate belt-friction --solver event --rtol 1e-10 --t-end 20 --output-interval 0.01 \
  --out "$out/belt_event.csv" --events-out "$out/belt_event_events.csv" --json > "$out/belt_event.json"
"$hysim" graph belt-friction > "$out/belt_friction.dot"
python3 - "$out/belt_moreau.json" "$out/belt_event.json" <<'PY'
import json, sys
m, e = (json.load(open(p)) for p in sys.argv[1:3])
for a, b in zip(m["phases"], e["phases"]):
    print(f"{a['kind']:5s} moreau [{a['t_start']:.4f}, {a['t_end']:.4f}]  event [{b['t_start']:.6f}, {b['t_end']:.6f}]")
PY

echo "== Convergence order and stick/slip agreement"
# The test command builds and runs them (the figures of docs/inclusions.md, held at their digits);
# in a tree where it has, they are printed here too.
if [ -x "$build/tests/inclusions_tests" ]; then
  "$build/tests/inclusions_tests" "[paradigms][convergence],[paradigms][events]" 2>&1 | grep -E -A1 "theta =|gap" | grep -v "^--"
else
  echo "(printed by: $build/tests/inclusions_tests '[paradigms]', built by bash scripts/test.sh)"
fi

echo "== Wall time per Moreau step"
if [ -x "$build/benchmarks/moreau_benchmark" ]; then
  "$build/benchmarks/moreau_benchmark" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true | grep median
else
  echo "(measured by: $build/benchmarks/moreau_benchmark, built by cmake --build $build; see bash scripts/benchmarks.sh)"
fi

if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,500
set datafile separator ","
set output "$out/belt_friction.png"
set title "Belt friction (Leine et al. 1998): stick-slip, Moreau (h = 1e-3) and event-driven"
set xlabel "t [s]"; set ylabel "velocity [m/s]"
set key bottom right
plot "$out/belt_moreau.csv" using 1:5 every 10 with lines lw 2 title "Moreau", \
     "$out/belt_event.csv" using 1:5 with lines dt 2 lw 2 title "event-driven (CVODE)"
GP
  echo "plot: $out/belt_friction.png"
fi
