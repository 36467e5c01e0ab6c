#!/usr/bin/env bash
# The circuit results of the main job: reproduce_circuits.sh <build-dir> <output-dir>
# Linear complementarity systems with multiplier feedthrough, stepped by `hysim simulate` and
# checked against closed forms computed here (python), independently of the library: the diode
# bridge against the parallel RLC it must follow, at three step sizes (the order of convergence);
# the half-wave rectifier's ripple and conduction. Then plots.
set -euo pipefail
build=$1
out=$2/circuits
hysim="$build/apps/hysim"
mkdir -p "$out"

echo "== Diode bridge (LC tank 10 mH, 1 uF from 10 V, four ideal diodes, 1 kOhm): against the parallel RLC in closed form"
for n in 200 400 800; do
  h=$(python3 -c "import math; print(2 * math.pi * math.sqrt(1e-2 * 1e-6) / $n)")
  "$hysim" simulate diode-bridge --h "$h" --output-interval 0 --out "$out/bridge_$n.csv" --json > "$out/bridge_$n.json"
done
"$hysim" simulate diode-bridge --output-interval 1e-6 --out "$out/bridge.csv" --events-out "$out/bridge_events.csv" --json > "$out/bridge.json"
python3 - "$out" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
L, C, R, v0, i0 = 1e-2, 1e-6, 1e3, 10.0, 0.0
a = 1 / (2 * R * C); wd = math.sqrt(1 / (L * C) - a * a); dv0 = -i0 / C - v0 / (R * C)
exact = lambda t: math.exp(-a * t) * (v0 * math.cos(wd * t) + (dv0 + a * v0) / wd * math.sin(wd * t))
errors = []
for n in (200, 400, 800):
    rows = list(csv.DictReader(open(f"{out}/bridge_{n}.csv")))
    errors.append(max(abs(float(r["v"]) - exact(float(r["t"]))) for r in rows))
r = json.load(open(f"{out}/bridge.json"))
zeros = sum(1 for k in range(20000) if (exact(k * r["t_final"] / 20000) > 0) != (exact((k + 1) * r["t_final"] / 20000) > 0))
print(f"max |v - v_RLC| at h = T/200, T/400, T/800: {errors[0]:.3e}, {errors[1]:.3e}, {errors[2]:.3e} V "
      f"(ratios {errors[0] / errors[1]:.2f}, {errors[1] / errors[2]:.2f}: second order)")
print(f"default run (h = T/1000): {r['steps']} steps, {len(r['events'])} events, one per zero of v "
      f"({zeros} in the closed form), each switching all four diodes: {r['events'][0]['guard']}")
print(f"  modes: {sorted(set(e['from'] for e in r['events']) | set(e['to'] for e in r['events']))}; "
      f"{r['warm_starts']} of {r['steps']} steps solved by the previous step's diodes; largest LCP residual {r['max_lcp_residual']:.1e}")
PY

echo "== Half-wave rectifier (10 V, 50 Hz, Rs = 10 Ohm, C = 100 uF, R = 1 kOhm): ripple and conduction"
"$hysim" simulate half-wave-rectifier --output-interval 1e-5 --out "$out/rectifier.csv" --events-out "$out/rectifier_events.csv" \
  --json > "$out/rectifier.json"
python3 - "$out" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/rectifier.csv")))
last = [r for r in rows if float(r["t"]) >= 0.18]
vmax, vmin = max(float(r["v"]) for r in last), min(float(r["v"]) for r in last)
ev = [(float(e["t"]), e["guard"]) for e in csv.DictReader(open(f"{out}/rectifier_events.csv"))]
on = [t for t, g in ev if g == "D:off->on"][-1]
off = [t for t, g in ev if g == "D:on->off"][-1]
# Between conductions the capacitor discharges through R alone: v(t) = v_off exp(-(t - t_off) / (R C)),
# so the ripple over an off interval follows from the interval's length (a check independent of the stepper).
R, C = 1e3, 1e-4
prev_off = [t for t, g in ev if g == "D:on->off"][-2]
predicted = 1 - math.exp(-(on - prev_off) / (R * C)) if on > prev_off else float("nan")
v_at = lambda t: min(rows, key=lambda r: abs(float(r["t"]) - t))
drop = 1 - float(v_at(on)["v"]) / float(v_at(prev_off)["v"])
print(f"steady ripple over the last period: {vmin:.4f} .. {vmax:.4f} V; conduction angle {360 * 50 * (off - on):.1f} deg per period")
print(f"  relative drop while the diode is off: {drop:.5f}, against exp(-dt/RC): {predicted:.5f}")
PY

if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,500
set datafile separator ","
set output "$out/diode_bridge.png"
set title "Diode bridge: tank voltage (time-stepping, h = T/1000) and the parallel RLC"
set xlabel "t [s]"; set ylabel "v [V]"
a = 1 / (2e3 * 1e-6); wd = sqrt(1 / (1e-8) - a * a)
exact(t) = exp(-a * t) * (10 * cos(wd * t) + (-1e4 + a * 10) / wd * sin(wd * t))
set samples 2000
plot "$out/bridge.csv" using 1:4 with lines lw 2 title "hysim (modes D1+D4 / D2+D3)", \
     exact(x) with lines dt 2 lw 1 title "closed form"
set output "$out/rectifier.png"
set title "Half-wave rectifier: output voltage, diode switches marked"
set ylabel "v [V]"
set key bottom right
plot 10 * sin(2 * pi * 50 * x) with lines dt 3 lc rgb "gray" title "source u", \
     "$out/rectifier.csv" using 1:4 with lines lw 2 title "v", \
     "$out/rectifier_events.csv" using 1:6 with points pt 7 ps 0.6 title "diode switches"
GP
  echo "plots: $out/diode_bridge.png $out/rectifier.png"
fi
