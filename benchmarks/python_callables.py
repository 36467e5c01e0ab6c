"""What Python costs: one thermostat (hysteresis, two modes, ~2500 switches over 2000 s) run three
ways on the same event-driven engine, and one long Moreau run end to end.

  catalogue   hysim.simulate("thermostat"): the model's C++ lambdas
  affine      a hysim.HybridModel of the same thermostat with hysim.Affine pieces (compiled M x + c)
  python      the same HybridModel with Python lambdas (one interpreter call per evaluation)

Prints the median wall time of each (of --reps runs), their ratios, the number of Python calls and
the cost of one call, (python - affine) / calls; then the overhead of the binding on a run whose
arrays are large (belt friction, Moreau, 1e6 steps, every step recorded): the call's wall time
against the solver's own wall_time_s measured inside the C++ run.

  PYTHONPATH=build/release/python python3 benchmarks/python_callables.py [--reps 7] [--json FILE]
"""
import argparse
import json
import statistics
import time

import numpy as np

import hysim

RATE, HEATER, AMBIENT, HIGH, LOW = 0.5, 30.0, 10.0, 22.0, 18.0


def thermostat(kind):
    m = hysim.HybridModel("thermostat-" + kind, states=["T"], units=["degC"])
    if kind == "affine":
        m.add_mode("heating", flow=hysim.Affine(np.array([[-RATE]]), np.array([RATE * HEATER])),
                   invariant=hysim.Affine(np.array([[-1.0]]), np.array([HIGH])))
        m.add_mode("cooling", flow=hysim.Affine(np.array([[-RATE]]), np.array([RATE * AMBIENT])),
                   invariant=hysim.Affine(np.array([[1.0]]), np.array([-LOW])))
        m.add_transition("too_warm", "heating", "cooling", guard=hysim.Affine(np.array([[1.0]]), np.array([-HIGH])), direction="rising")
        m.add_transition("too_cold", "cooling", "heating", guard=hysim.Affine(np.array([[1.0]]), np.array([-LOW])), direction="falling")
    else:
        m.add_mode("heating", flow=lambda t, x, u: [RATE * (HEATER - x[0])], invariant=lambda t, x, u: [HIGH - x[0]], invariant_dim=1)
        m.add_mode("cooling", flow=lambda t, x, u: [RATE * (AMBIENT - x[0])], invariant=lambda t, x, u: [x[0] - LOW], invariant_dim=1)
        m.add_transition("too_warm", "heating", "cooling", guard=lambda t, x, u: x[0] - HIGH, direction="rising")
        m.add_transition("too_cold", "cooling", "heating", guard=lambda t, x, u: x[0] - LOW, direction="falling")
    return m


def timed(run, reps):
    times, result = [], None
    for _ in range(reps):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--reps", type=int, default=7)
    parser.add_argument("--t-end", type=float, default=2000.0)
    parser.add_argument("--json")
    args = parser.parse_args()
    t_end = args.t_end

    runs = {
        "catalogue": lambda: hysim.simulate("thermostat", t_end=t_end, x0=[LOW]),
        "affine": (lambda m: lambda: m.simulate(x0=[LOW], mode="heating", t_end=t_end))(thermostat("affine")),
        "python": (lambda m: lambda: m.simulate(x0=[LOW], mode="heating", t_end=t_end))(thermostat("python")),
    }
    medians, results = {}, {}
    for name, run in runs.items():
        medians[name], results[name] = timed(run, args.reps)
    reference = [e["t"] for e in results["catalogue"].events]
    for name in ("affine", "python"):
        times = [e["t"] for e in results[name].events]
        assert len(times) == len(reference), (name, len(times), len(reference))
        worst = max(abs(a - b) for a, b in zip(times, reference))
        print(f"{name}: the same {len(times)} switches as the catalogue's thermostat, times within {worst:.2e} s")
    calls = results["python"].python_calls
    per_call = (medians["python"] - medians["affine"]) / calls
    for name in runs:
        print(f"thermostat {name:9s}: median {medians[name] * 1e3:8.2f} ms  ({medians[name] / medians['catalogue']:.2f}x the catalogue's)")
    print(f"python callables: {calls} calls, {per_call * 1e6:.2f} us per call ((python - affine) / calls)")

    # The binding's own cost: the call against the C++ solver's wall time, for a run recorded
    # every 1000th step and for the same run recorded at every step (1e6 samples into numpy).
    overhead = {}
    for interval in (1e-2, 0.0):
        options = {"output_interval": interval} if interval else {}
        big = lambda: hysim.simulate("belt-friction", solver="moreau", h=1e-5, t_end=10, **options)  # noqa: E731
        wall, run = timed(big, args.reps)
        inner = run.wall_time_s
        overhead[len(run.t)] = (wall, inner)
        print(f"belt-friction Moreau, 1e6 steps, {len(run.t)} samples: call {wall * 1e3:.1f} ms, solver {inner * 1e3:.1f} ms "
              f"({wall / inner:.3f}x: the rest is the report, JSON and arrays)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"medians_s": medians, "python_calls": calls, "seconds_per_call": per_call,
                       "moreau_call_and_solver_s_by_samples": overhead, "reps": args.reps}, f, indent=2)


if __name__ == "__main__":
    main()
