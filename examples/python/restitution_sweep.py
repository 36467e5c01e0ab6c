"""A parameter sweep: the bouncing ball's Zeno time against its coefficient of restitution, from
hysim's event-driven runs (the accumulation it completes) and from the closed form
t_inf = t1 (1 + e) / (1 - e), t1 = sqrt(2 h0 / g). At e = 0.1 the impacts come too fast for the default
tolerances to see their geometric accumulation: the run stops with status "zeno" and says so, and the
sweep shows it as not completed. Usage: python3 restitution_sweep.py [OUTPUT_DIR]"""
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import hysim

g, h0 = 9.81, 1.0
t1 = math.sqrt(2 * h0 / g)
es = [0.1 * k for k in range(1, 10)]
done, simulated, closed = [], [], []
for e in es:
    run = hysim.simulate("bouncing-ball", t_end=50, params={"restitution": e, "gravity": g}, x0=[h0, 0.0])
    t_inf = t1 * (1 + e) / (1 - e)
    if not run.accumulations:
        print(f"e = {e:.1f}: not completed, status {run.status}: {run.message[:80]}...")
        continue
    done.append(e)
    simulated.append(run.accumulations[0]["t_inf"])
    closed.append(t_inf)
    print(f"e = {e:.1f}: t_inf = {simulated[-1]:.9f} s (closed form {t_inf:.9f} s), {len(run.events)} events, status {run.status}")

fig, ax = plt.subplots()
ax.plot(done, closed, "k-", label="closed form t1 (1 + e) / (1 - e)")
ax.plot(done, simulated, "o", label="hysim (event-driven, Zeno completed)")
ax.set(xlabel="coefficient of restitution e", ylabel="Zeno time t_inf [s]", yscale="log")
ax.legend()
fig.savefig((sys.argv[1] if len(sys.argv) > 1 else ".") + "/restitution_sweep.png", dpi=110)
worst = max(abs(s - c) / c for s, c in zip(simulated, closed))
print("restitution_sweep:", "PASS" if worst < 1e-6 and len(done) >= 8 else "FAIL",
      f"({len(done)} of {len(es)} accumulations completed, largest relative error {worst:.2e})")
