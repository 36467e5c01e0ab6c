#!/usr/bin/env bash
# Runs the reproduction with a built tree: reproduce.sh <build-dir> <output-dir>
# Each section prints its measured figures; files (CSV, JSON, DOT, PNG) go to <output-dir>.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1
out=$2
hysim="$build/apps/hysim"
mkdir -p "$out"

echo "== Bouncing ball (event-driven, CVODE root-finding): impacts and their accumulation (Zeno) completed"
"$hysim" simulate bouncing-ball --t-end 5 --rtol 1e-10 --atol 1e-14 --output-interval 0.002 \
  --out "$out/bouncing_ball.csv" --events-out "$out/bouncing_ball_events.csv" --json > "$out/bouncing_ball.json"
python3 - "$out/bouncing_ball.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
g, e, h0 = 9.81, 0.8, 1.0
t1 = math.sqrt(2 * h0 / g)
t_inf = t1 * (1 + 2 * e / (1 - e))
impacts = [ev for ev in r["events"] if ev["guard"] == "impact"]
exact = [t1 + sum(2 * e**i * t1 for i in range(1, k)) for k in range(1, len(impacts) + 1)]
errs = [abs(ev["t"] - ex) for ev, ex in zip(impacts, exact)][:20]
z = r["accumulations"][0]
print(f"status {r['status']} at t = {r['t_final']:.10f} s, {len(impacts)} impacts; accumulation completed at "
      f"t_inf = {z['t_inf']:.10f} s (analytic {t_inf:.10f} s), then h = {r['final_state']['h']}, v = {r['final_state']['v']}")
print(f"worst error of the first {len(errs)} impact times: {max(errs):.3e} s")
PY

echo "== Thermostat (event-driven): hysteresis orbit"
"$hysim" simulate thermostat --t-end 20 --rtol 1e-10 --output-interval 0.01 --out "$out/thermostat.csv" \
  --events-out "$out/thermostat_events.csv" 2> "$out/thermostat_summary.txt"
cat "$out/thermostat_summary.txt"

"$hysim" graph bouncing-ball > "$out/bouncing_ball.dot"
"$hysim" graph thermostat > "$out/thermostat.dot"

if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,500
set datafile separator ","
set key autotitle columnhead
set output "$out/bouncing_ball.png"
set title "Bouncing ball: height (event-driven, CVODE)"
set xlabel "t [s]"; set ylabel "h [m]"
plot "$out/bouncing_ball.csv" using 1:4 with lines title "h(t)", \
     "$out/bouncing_ball_events.csv" using 1:6 with points pt 7 ps 0.6 title "impacts"
set output "$out/thermostat.png"
set title "Thermostat with hysteresis"
set ylabel "temperature"
plot "$out/thermostat.csv" using 1:4 with lines title "x(t)"
GP
  echo "plots: $out/bouncing_ball.png $out/thermostat.png"
fi

echo
echo "== Observer gains by LMI synthesis (CSDP), certificates re-checked independently"
for system in beam rotor; do
  echo "-- $system: the paper's gains"
  "$hysim" design "$system" --verify-paper --json > "$out/design_${system}_paper.json" || true
  "$hysim" design "$system" --verify-paper 2>&1 | sed -n '1,12p' || true
  echo "-- $system: synthesis (maximum decay rate)"
  "$hysim" design "$system" --json > "$out/design_${system}.json"
  "$hysim" design "$system" 2>&1 | sed -n '1,12p'
done

echo
bash "$here/reproduce_inclusions.sh" "$build" "$out"

echo
bash "$here/reproduce_impacts.sh" "$build" "$out"

echo
bash "$here/reproduce_circuits.sh" "$build" "$out"

echo "results in $out"
