"""The paper's Fig. 3(b): the beam's output y2 and the observer's estimate, zoomed on the transient
(b.1) and on the steady state (b.2). Usage: python3 fig3b.py [OUTPUT_DIR]"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hysim

beam = hysim.observe("beam", mode="sampled", h=1e-4, t_end=2.0)  # the paper's gains, 35 Hz, 50 N
fig, (b1, b2) = plt.subplots(2, 1, figsize=(7, 6))
for ax, (a, b), title in [(b1, (0.0, 0.1), "(b.1) transient"), (b2, (1.9, 2.0), "(b.2) steady state")]:
    window = (beam.t >= a) & (beam.t <= b)
    ax.plot(beam.t[window], beam.y[window], label="y2 (model)")
    ax.plot(beam.t[window], beam.yhat[window], "--", label="y2 estimate (observer)")
    ax.set(title=title, xlabel="t [s]", ylabel="[m]")
    ax.legend()
fig.tight_layout()
fig.savefig((sys.argv[1] if len(sys.argv) > 1 else ".") + "/fig3b.png", dpi=110)

peak, late = np.abs(beam.e_o).max(), np.abs(beam.e_o[beam.t >= 1.9]).max()
print(f"settling time {beam.settling_time_s:.3f} s (paper: below 0.7 s); |e_o| peak {peak:.3g} m, last 0.1 s {late:.3g} m")
for finding in beam.findings:
    print("finding:", finding)
print("fig3b:", "PASS" if late < 0.01 * peak else "FAIL", f"(steady-state error {late / peak:.2%} of its peak)")
