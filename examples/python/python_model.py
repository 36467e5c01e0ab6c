"""A model written in Python: the pumped tank of docs/tutorials/1-first-hybrid-model.md (a level
controller with hysteresis) as a hysim.HybridModel whose flows, invariants, guards and resets are
Python functions, run by the same event-driven engine as the C++ example, and checked against the
same closed form. Then a block with Coulomb friction as a hysim.LureInclusion from numpy matrices.
Usage: python3 python_model.py [OUTPUT_DIR]"""
import math
import sys

import numpy as np

import hysim

area, valve = 2.0, 0.5      # A [m^2], a [m^2/s]
h_low, h_high = 1.0, 2.0    # the controller's band [m]
pump_flow = 1.6             # u [m^3/s]

tank = hysim.HybridModel("tank", states=["h", "tau"], units=["m", "s"])  # tau: time since the last switch
tank.add_mode("pump_on", flow=lambda t, x, u: [(pump_flow - valve * x[0]) / area, 1.0],
              invariant=lambda t, x, u: [h_high - x[0]], invariant_dim=1)
tank.add_mode("pump_off", flow=lambda t, x, u: [-valve * x[0] / area, 1.0],
              invariant=lambda t, x, u: [x[0] - h_low], invariant_dim=1)
restart_timer = lambda t, x, u: [x[0], 0.0]  # noqa: E731
tank.add_transition("stop_pump", "pump_on", "pump_off", guard=lambda t, x, u: x[0] - h_high, direction="rising", reset=restart_timer)
tank.add_transition("start_pump", "pump_off", "pump_on", guard=lambda t, x, u: x[0] - h_low, direction="falling", reset=restart_timer)

run = tank.simulate(x0=[0.5, 0.0], t_end=20, rtol=1e-10, atol=1e-12)
print(f"{run.status}: {len(run.events)} events, started in {run.mode[0]}, ended in {run.final_mode} at h = {run.final_state['h']:.4f} m")

# The closed form: exponential phases with T = A / a and h_inf = u / a.
T, h_inf = area / valve, pump_flow / valve
first_fill = T * math.log((h_inf - 0.5) / (h_inf - h_high))
drain, fill = T * math.log(h_high / h_low), T * math.log((h_inf - h_low) / (h_inf - h_high))
expected, worst = 0.0, 0.0
print(f"{'t [s]':>10}  {'event':<11} {'phase [s]':>12} {'analytic [s]':>12} {'error [s]':>10}")
for k, event in enumerate(run.events):
    phase = first_fill if k == 0 else (fill if event["guard"] == "stop_pump" else drain)
    expected += phase
    error = max(abs(event["t"] - expected), abs(event["x_minus"]["tau"] - phase))
    worst = max(worst, error)
    print(f"{event['t']:10.6f}  {event['guard']:<11} {event['x_minus']['tau']:12.8f} {phase:12.8f} {error:10.1e}")
print(f"{run.python_calls} calls into Python")

# A block with Coulomb friction, x = (p, v): p' = v, v' in -mu g Sign(v); from v0 it stops at v0 / (mu g).
mu_g, v0 = 0.5, 2.0
block = hysim.LureInclusion("block", A=np.array([[0.0, 1.0], [0.0, 0.0]]), G=[[0.0], [1.0]], H=[[0.0, 1.0]],
                            laws=[hysim.laws.sign(-mu_g, mu_g)], states=["p", "v"], units=["m", "m/s"])
slide = block.simulate(x0=[0.0, v0], t_end=6, solver="event")
stop = slide.phases[-1]["t_start"]
print(f"block: {' -> '.join(p['kind'] for p in slide.phases)}, stuck from t = {stop:.9f} s (closed form {v0 / mu_g:.9f} s) "
      f"at p = {slide.final_state['p']:.9f} m (closed form {v0 ** 2 / (2 * mu_g):.9f} m)")

ok = run.ok and len(run.events) == 7 and worst < 1e-6 and abs(stop - v0 / mu_g) < 1e-8
print("python_model:", "PASS" if ok else "FAIL", "the tank's switching times and the block's stop match the closed form")
