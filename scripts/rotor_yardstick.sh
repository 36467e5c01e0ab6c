#!/usr/bin/env bash
# The rotor's Moreau step through MoreauStepper::advance_to next to the hand-written yardstick
# (rotor_moreau_twin.cpp, kept outside the project), measured side by side in one run:
#   scripts/rotor_yardstick.sh [--rounds N] [--cpu C] [--yardstick PATH] [build-dir]
# PATH is the yardstick's .cpp or the directory holding it (default: $HYSIM_YARDSTICKS, then
# ../shared/yardsticks next to the checkout); build-dir defaults to build/release (a Release tree).
# Builds the yardstick as its header says (g++ -O2 -DNDEBUG -std=c++17) and the project's
# rotor_yardstick_run, checks that both integrate the same system (the project run uses the
# yardstick's coefficients and passes it its own loop slope m; final plant states within 1e-9 at
# 2 s and 20 s, the observer error e^T e at 2 s within 1e-3 relative), then runs them interleaved
# for N rounds (default 11; the order alternates each round) pinned to one core with taskset when
# available (core C, default the last one). Prints every round, the medians (ns per step, h = 1e-4, T = 20 s) and the
# ratios project / yardstick for the plant and for plant + observer. On a shared machine only the
# ratios within one run mean something.
set -euo pipefail
rounds=11
cpu=""
yardstick="${HYSIM_YARDSTICKS:-}"
args=()
while (($#)); do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    --yardstick) yardstick=$2; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${args[0]:-$root/build/release}"
[[ -z $yardstick ]] && yardstick="$root/../shared/yardsticks"
[[ -d $yardstick ]] && yardstick="$yardstick/rotor_moreau_twin.cpp"
if [[ ! -f $yardstick ]]; then
  echo "rotor_yardstick.sh: no yardstick at '$yardstick' (give --yardstick PATH or set HYSIM_YARDSTICKS)" >&2
  exit 2
fi
if ! [[ $rounds =~ ^[0-9]+$ ]] || ((rounds < 1)); then
  echo "rotor_yardstick.sh: --rounds needs a positive integer, got '$rounds'" >&2
  exit 2
fi

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
if ! grep -q '^CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt"; then
  echo "warning: $build is not a Release tree; timings will not mean much" >&2
fi
cmake --build "$build" -j2 --target rotor_yardstick_run
project="$build/benchmarks/rotor_yardstick_run"
twin="$build/benchmarks/rotor_moreau_twin"
g++ -O2 -DNDEBUG -std=c++17 -o "$twin" "$yardstick"

pin=()
if command -v taskset > /dev/null; then
  [[ -z $cpu ]] && cpu=$(($(nproc) - 1))
  pin=(taskset -c "$cpu")
  echo "pinned to core $cpu"
else
  echo "taskset not found: not pinned"
fi

h=1e-4
T=20
# The project's loop slope m (loop_transform() of the law), passed to the yardstick in full.
m=$("$project" "$h" 0.001 --yardstick-coefficients | python3 -c 'import json, sys; print(repr(json.load(sys.stdin)["m"]))')
echo "h = $h, T = $T, m = $m; $rounds rounds"
runs=$(mktemp)
trap 'rm -f "$runs"' EXIT
# The agreement check at T = 2 s, where the observer error e^T e (~6e-2) is far above its rounding
# floor (at 20 s it is ~1e-23, noise of the last bits of nearly equal states).
echo "check $("$twin" "$h" 2 "$m")" >> "$runs"
echo "check $("$project" "$h" 2 "$m" --yardstick-coefficients)" >> "$runs"
for ((r = 0; r < rounds; ++r)); do
  if ((r % 2 == 0)); then order=(twin project); else order=(project twin); fi
  for who in "${order[@]}"; do
    if [[ $who == twin ]]; then
      line=$("${pin[@]}" "$twin" "$h" "$T" "$m")
    else
      line=$("${pin[@]}" "$project" "$h" "$T" "$m" --yardstick-coefficients)
    fi
    echo "$who $line" >> "$runs"
  done
done

python3 - "$runs" <<'PY'
import json, statistics, sys
runs = {"twin": [], "project": [], "check": []}
for line in open(sys.argv[1]):
    who, text = line.split(" ", 1)
    runs[who].append(json.loads(text))
twin, project = runs["twin"], runs["project"]
for k, (a, b) in enumerate(zip(twin, project)):
    print(f"round {k + 1:2d}: yardstick {a['plant_ns_per_step']:7.1f} / {a['plant_observer_ns_per_step']:7.1f} ns, "
          f"hysim {b['plant_ns_per_step']:7.1f} / {b['plant_observer_ns_per_step']:7.1f} ns (plant / plant + observer)")
# The same computation: the final plant state at T agrees to the yardstick's 9 printed decimals
# (1e-9), and at 2 s so does it and the observer error e^T e (to 1e-3 relative, 4 printed digits).
def plant_gap(a, b):
    return max(abs(p - q) for p, q in zip(a["x_T"], b["x_T"]))
(c_twin, c_project), a, b = runs["check"], twin[0], project[0]
dx, dx2 = plant_gap(a, b), plant_gap(c_twin, c_project)
de = abs(c_twin["eTe_T"] - c_project["eTe_T"]) / abs(c_twin["eTe_T"])
same = a["steps"] == b["steps"] and dx <= 1e-9 and dx2 <= 1e-9 and de <= 1e-3
print(f"agreement: {a['steps']} / {b['steps']} steps; max |x_T - x_T'| = {dx:.1e} at T = {a['T']:g} s, {dx2:.1e} at 2 s "
      f"(tolerance 1e-9); e^T e at 2 s {c_twin['eTe_T']:.4g} / {c_project['eTe_T']:.4g} (relative {de:.1e}, tolerance 1e-3): "
      f"{'same computation' if same else 'DIFFERENT'}")
for key, name in (("plant_ns_per_step", "plant"), ("plant_observer_ns_per_step", "plant + observer")):
    t = statistics.median(r[key] for r in twin)
    p = statistics.median(r[key] for r in project)
    print(f"{name:17s} median ns/step: yardstick {t:7.1f}, hysim {p:7.1f}, ratio {p / t:.2f}")
sys.exit(0 if same else 1)
PY
