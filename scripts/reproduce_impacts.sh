#!/usr/bin/env bash
# The impact results of the main job: reproduce_impacts.sh <build-dir> <output-dir>
# Each section runs `hysim simulate` on a mechanical model and checks the run against a closed
# form computed here (python), independently of the library: the bouncing ball's impact times and
# accumulation time, the impact oscillator's period-one orbit, Newton's cradle's invariants, the
# rolling disk's slip-to-roll transition (friction).
# Then the oscillator's bifurcation diagram over omega (the hybrid strategy), and plots.
set -euo pipefail
build=$1
out=$2/impacts
hysim="$build/apps/hysim"
mkdir -p "$out"

echo "== Bouncing ball (h0 = 1 m, e = 0.8): event-driven with Zeno completion, Moreau-Jean, hybrid"
"$hysim" simulate bouncing-ball --t-end 6 --rtol 1e-10 --atol 1e-14 --output-interval 0.002 \
  --out "$out/ball_event.csv" --events-out "$out/ball_event_events.csv" --json > "$out/ball_event.json"
for h in 1e-3 1e-4; do
  "$hysim" simulate bouncing-ball --solver moreau-jean --h "$h" --t-end 6 --output-interval 0.002 \
    --out "$out/ball_moreau_jean_$h.csv" --json > "$out/ball_moreau_jean_$h.json"
done
python3 - "$out" <<'PY'
import json, math, sys
out = sys.argv[1]
g, e, h0 = 9.81, 0.8, 1.0
t1 = math.sqrt(2 * h0 / g)
t_inf = t1 * (1 + 2 * e / (1 - e))
impact = lambda k: t1 + sum(2 * e**i * t1 for i in range(1, k))
r = json.load(open(f"{out}/ball_event.json"))
impacts = [ev for ev in r["events"] if ev["guard"] == "impact"]
worst = max(abs(ev["t"] - impact(k + 1)) for k, ev in enumerate(impacts))
z = r["accumulations"][0]
print(f"event-driven: {len(impacts)} impacts (worst time error {worst:.2e} s), {len(r['events'])} events in all; "
      f"accumulation t_inf = {z['t_inf']:.12f} s against {t_inf:.12f} s: error {abs(z['t_inf'] - t_inf):.2e} s")
print(f"  after t_inf: h = {r['final_state']['h']}, v = {r['final_state']['v']} ({r['final_mode']}); skipped bounces below {z['skipped_height']:.1e} m")
for h in ("1e-3", "1e-4"):
    m = json.load(open(f"{out}/ball_moreau_jean_{h}.json"))
    settle = [ev["t"] for ev in m["events"] if ev["guard"] == "free->contact"]
    print(f"Moreau-Jean h = {h}: {m['impacts']} impacts, at rest from t = {settle[-1]:.4f} s (t_inf + {settle[-1] - t_inf:.4f} s), "
          f"deepest penetration {-m['min_gap']:.2e} m, final v = {m['final_state']['v']}")
PY

echo "== Impact oscillator (r = 0.8, sigma = 0): the one-impact-per-period orbit from rest on the stop"
python3 - > "$out/orbits.txt" <<'PY'
import math
for w in (2.5, 1.5):
    r = 0.8
    a = 1 / (1 - w * w); k = 1 / math.tan(math.pi / w); p = (1 + r) * k / 2; q = (1 - r) / (2 * w)
    V = 2 * abs(a) / math.sqrt((1 + r)**2 * k * k + (1 - r)**2 / (w * w))
    phi = math.atan2(-q * V / a, p * V / a) % (2 * math.pi)
    print(w, phi / w, V)
PY
while read -r omega phase V; do
  T=$(python3 -c "import math; print(200 * 2 * math.pi / $omega)")
  "$hysim" simulate impact-oscillator --param omega="$omega" --t-end "$T" --rtol 1e-12 --atol 1e-14 \
    --events-out "$out/oscillator_${omega}_event.csv" --json > "$out/oscillator_${omega}_event.json"
  for h in 1e-3 1e-4; do
    "$hysim" simulate impact-oscillator --param omega="$omega" --solver moreau-jean --h "$h" --t-end "$T" \
      --events-out "$out/oscillator_${omega}_mj_$h.csv" --json > "$out/oscillator_${omega}_mj_$h.json"
  done
  python3 - "$out" "$omega" "$phase" "$V" <<'PY'
import json, math, sys
out, w, phase, V = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
T = 2 * math.pi / w
def last_impact(name):
    r = json.load(open(f"{out}/oscillator_{sys.argv[2]}_{name}.json"))
    ev = [e for e in r["events"] if e["guard"] == "impact"][-1]
    return math.fmod(ev["t"], T), ev["x_minus"]["v"]
print(f"omega = {w}: closed form t* = {phase:.12f}, V = {V:.12f}")
for name in ("event", "mj_1e-3", "mj_1e-4"):
    p, v = last_impact(name)
    print(f"  {name:9}: t* = {p:.12f} (error {abs(p - phase):.2e}), V = {v:.12f} (error {abs(v - V):.2e})")
PY
done < "$out/orbits.txt"

echo "== Impact oscillator: bifurcation diagram over omega (hybrid strategy, 300 periods, the last 40 impacts)"
: > "$out/bifurcation.csv"
for omega in $(python3 -c "print(' '.join(f'{1.2 + 0.02 * i:.2f}' for i in range(141)))"); do
  [[ $omega == 2.00 || $omega == 3.00 || $omega == 4.00 ]] && continue  # omega = 1/n of the period map: T a multiple of 2 pi / n
  T=$(python3 -c "import math; print(300 * 2 * math.pi / $omega)")
  "$hysim" simulate impact-oscillator --param omega="$omega" --solver hybrid --h 1e-4 --t-end "$T" \
    --events-out "$out/bif_events.csv" > /dev/null 2>&1 || { echo "  omega = $omega: run failed"; continue; }
  python3 - "$out/bif_events.csv" "$omega" >> "$out/bifurcation.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["guard"] == "impact"]
for r in rows[-40:]:
    print(f"{sys.argv[2]},{float(r['v_minus'])}")
PY
done
rm -f "$out/bif_events.csv"
echo "  $(wc -l < "$out/bifurcation.csv") points in $out/bifurcation.csv"

echo "== Newton's cradle (5 balls, e = 1): with gaps (sequential) and touching (the simultaneous impact law)"
for gap in 1e-3 0; do
  for solver in event moreau-jean; do
    "$hysim" simulate newton-cradle --param gap="$gap" --solver "$solver" --t-end 0.1 ${solver:+$([[ $solver == moreau-jean ]] && echo --h 1e-5)} \
      --json > "$out/cradle_${gap}_${solver}.json"
  done
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
for gap in ("1e-3", "0"):
    for solver in ("event", "moreau-jean"):
        r = json.load(open(f"{out}/cradle_{gap}_{solver}.json"))
        v = [r["final_state"][f"v{i}"] for i in range(5)]
        print(f"gap {gap:5} {solver:11}: v = ({', '.join(f'{x:.6f}' for x in v)}), momentum {sum(v):.15f}, energy {0.5 * sum(x * x for x in v):.15f}")
PY

echo "== The paper's beam with a rigid stop in place of its one-sided spring: event-driven alone, then hybrid"
"$hysim" simulate beam-stop --json > "$out/beam_stop_event.json" || true
"$hysim" simulate beam-stop --solver hybrid --h 1e-5 --json > "$out/beam_stop_hybrid.json"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
e = json.load(open(f"{out}/beam_stop_event.json"))
h = json.load(open(f"{out}/beam_stop_hybrid.json"))
print(f"event-driven alone: {e['status']} at t = {e['t_final']:.6f} s after {e['impacts']} impacts")
switches = ", ".join("%s->%s at %.6f" % (w["from"], w["to"], w["t"]) for w in h["switches"])
print(f"hybrid: {h['status']} at t = {h['t_final']} s, {h['impacts']} impacts, {len(h['switches'])} switches "
      f"({switches}), {h['event_steps']} CVODE and {h['moreau_jean_steps']} Moreau-Jean steps")
PY

echo "== Rolling disk (Coulomb friction, mu = 0.3): launched sliding at 2 m/s, it rolls from t = v0 / (3 mu g) at 2 v0 / 3"
for h in 1e-3 1e-4; do
  "$hysim" simulate rolling-disk --h "$h" --output-interval 0.002 --out "$out/disk_$h.csv" --json > "$out/disk_$h.json"
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
mu, g, v0, r, m = 0.3, 9.81, 2.0, 0.1, 1.0
t_roll = v0 / (3 * mu * g)
for h in ("1e-3", "1e-4"):
    d = json.load(open(f"{out}/disk_{h}.json"))
    roll = [e["t"] for e in d["events"] if e["guard"] == "slip->contact"][0]
    s = d["final_state"]
    lost = 0.5 * m * v0**2 - 0.5 * m * s["vx"]**2 - 0.25 * m * r * r * s["omega"]**2
    print(f"Moreau-Jean h = {h}: rolls at t = {roll:.4f} s (closed form {t_roll:.6f}), vx = {s['vx']:.12f} (2 v0 / 3 = {2 * v0 / 3:.12f}), "
          f"slip at the end {s['vx'] - r * s['omega']:.1e}, energy lost {lost:.12f} J (m v0^2 / 6 = {m * v0**2 / 6:.12f})")
PY

echo "== Pendulum against a wall (a nonlinear Lagrangian system): impact speed against the energy's closed form"
for h in 1e-3 1e-4; do
  "$hysim" simulate pendulum-wall --h "$h" --json > "$out/pendulum_$h.json"
done
python3 - "$out" <<'PY'
import json, math, sys
out = sys.argv[1]
g, L, wall, theta0, e = 9.81, 1.0, 0.3, -0.8, 0.7
speed = math.sqrt(2 * g / L * (math.cos(wall) - math.cos(theta0)))
for h in ("1e-3", "1e-4"):
    r = json.load(open(f"{out}/pendulum_{h}.json"))
    ev = r["events"][0]
    print(f"Moreau-Jean h = {h}: first impact at t = {ev['t']:.4f} s, omega- = {ev['x_minus']['omega']:.6f} rad/s "
          f"(energy: {speed:.6f}, error {abs(ev['x_minus']['omega'] - speed):.1e}), omega+ / omega- = {ev['x_plus']['omega'] / ev['x_minus']['omega']:.12f}, "
          f"{r['impacts']} impacts, deepest penetration {-r['min_gap']:.1e}")
PY

if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,500
set datafile separator ","
set output "$out/ball.png"
set title "Bouncing ball (e = 0.8): event-driven with Zeno completion and Moreau-Jean"
set xlabel "t [s]"; set ylabel "h [m]"
plot "$out/ball_event.csv" using 1:4 with lines lw 2 title "event-driven", \
     "$out/ball_moreau_jean_1e-3.csv" using 1:4 with lines dt 2 title "Moreau-Jean h = 1e-3"
set output "$out/bifurcation.png"
set title "Impact oscillator x'' + x = cos(omega t), stop at 0, r = 0.8: impact velocities (last 40 of 300 periods)"
set xlabel "omega"; set ylabel "impact velocity v-"
plot "$out/bifurcation.csv" using 1:2 with points pt 7 ps 0.3 notitle
GP
  echo "plots: $out/ball.png $out/bifurcation.png"
fi
