#!/usr/bin/env bash
# The rotor's Moreau step through MoreauStepper::advance_to next to the hand-written yardstick
# (rotor_moreau_twin.cpp, kept outside the project), measured side by side in one run:
#   scripts/rotor_yardstick.sh [--rounds N] [--cpu C] [--yardstick PATH] [build-dir]
# PATH is the yardstick's .cpp or the directory holding it (default: $HYSIM_YARDSTICKS, then
# ../shared/yardsticks next to the checkout); build-dir defaults to build/release (a Release tree).
# Builds the yardstick as its header says (g++ -O2 -DNDEBUG -std=c++17) and the project's
# rotor_yardstick_run, checks that both integrate the same system (final plant state within 1e-9,
# final observer error e^T e within 1 % of each other; the project run uses the yardstick's
# coefficients and passes it its own loop slope m), then runs them interleaved for N rounds (default
# 11; the order alternates each round) pinned to one core with taskset when available (core C,
# default the last one). Prints every round, the medians (ns per step, h = 1e-4, T = 20 s) and the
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
runs = {"twin": [], "project": []}
for line in open(sys.argv[1]):
    who, text = line.split(" ", 1)
    runs[who].append(json.loads(text))
twin, project = runs["twin"], runs["project"]
for k, (a, b) in enumerate(zip(twin, project)):
    print(f"round {k + 1:2d}: yardstick {a['plant_ns_per_step']:7.1f} / {a['plant_observer_ns_per_step']:7.1f} ns, "
          f"hysim {b['plant_ns_per_step']:7.1f} / {b['plant_observer_ns_per_step']:7.1f} ns (plant / plant + observer)")
# The same computation: final plant state to 1e-9, final observer error e^T e to 1 % (it is ~1e-22,
# a difference of nearly equal states, so rounding shows in its leading digits sooner).
a, b = twin[0], project[0]
dx = max(abs(p - q) for p, q in zip(a["x_T"], b["x_T"]))
de = abs(a["eTe_T"] - b["eTe_T"]) / max(abs(a["eTe_T"]), 1e-300)
same = a["steps"] == b["steps"] and dx <= 1e-9 and de <= 1e-2
print(f"agreement: steps {a['steps']} / {b['steps']}, max |x_T - x_T'| = {dx:.2e} (tolerance 1e-9), "
      f"e^T e {a['eTe_T']:.3e} / {b['eTe_T']:.3e} (relative {de:.1e}, tolerance 1e-2): {'same computation' if same else 'DIFFERENT'}")
for key, name in (("plant_ns_per_step", "plant"), ("plant_observer_ns_per_step", "plant + observer")):
    t = statistics.median(r[key] for r in twin)
    p = statistics.median(r[key] for r in project)
    print(f"{name:17s} median ns/step: yardstick {t:7.1f}, hysim {p:7.1f}, ratio {p / t:.2f}")
sys.exit(0 if same else 1)
PY
