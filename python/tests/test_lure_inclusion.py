"""hysim.LureInclusion: a differential inclusion from numpy matrices and library laws, run compiled.
A block with Coulomb friction against its closed form (both paradigms), a non-monotone Stribeck law
loop-transformed, the same numbers as the catalogue's belt-friction written out by hand, and the
checks that refuse a malformed inclusion."""
import math

import numpy as np
import pytest

import hysim


def block(mu_g=0.5):
    # x' = v, v' in -mu g sign(v): slides from v0 and sticks for good at t = v0 / (mu g).
    return hysim.LureInclusion("block", A=[[0, 1], [0, 0]], G=[[0], [1]], H=[[0, 1]], laws=[hysim.laws.sign(-mu_g, mu_g)],
                               states=["x", "v"], units=["m", "m/s"])


def test_a_block_with_coulomb_friction_stops_where_the_closed_form_says():
    v0, a = 2.0, 0.5
    exact = block(a).simulate(x0=[0.0, v0], t_end=5, solver="event")
    assert exact.ok and [p["kind"] for p in exact.phases] == ["slip", "stick"]
    assert exact.phases[1]["t_start"] == pytest.approx(v0 / a, abs=1e-9)
    assert exact.final_state["x"] == pytest.approx(v0**2 / (2 * a), abs=1e-8)
    for h in (1e-2, 1e-3):
        run = block(a).simulate(x0=[0.0, v0], t_end=5, h=h)
        assert run.solver == "moreau"
        assert run.final_state["v"] == 0.0  # sticking is exact, not chattering
        assert abs(run.phases[1]["t_start"] - v0 / a) <= h * (1 + 1e-9)
        assert abs(run.final_state["x"] - v0**2 / (2 * a)) <= v0 * h
    stuck = run.t >= run.phases[1]["t_start"]
    assert np.all(run["v"][stuck] == 0.0)


def test_two_blocks_two_laws_each_stop_at_its_own_time():
    # l = 2: decoupled blocks (x1, v1), (x2, v2) with mu g = 0.5 and 1, from v = 2 and 1.
    A = np.zeros((4, 4))
    A[0, 1] = A[2, 3] = 1.0
    G = np.zeros((4, 2))
    G[1, 0] = G[3, 1] = 1.0
    pair = hysim.LureInclusion("pair", A=A, G=G, H=G.T, laws=[hysim.laws.sign(-0.5, 0.5), hysim.laws.sign(-1, 1)])
    run = pair.simulate(x0=[0, 2, 0, 1], t_end=6, h=1e-3)
    assert run.ok and run.final_state["x2"] == 0.0 and run.final_state["x4"] == 0.0
    assert run.final_state["x1"] == pytest.approx(4.0, abs=2e-3)
    assert run.final_state["x3"] == pytest.approx(0.5, abs=1e-3)
    # Each law has its own phase: the second block sticks at t = 1, the first at t = 4.
    stop = {1: None, 3: None}
    for k in stop:
        moving = np.nonzero(run.x[:, k] != 0.0)[0]
        stop[k] = run.t[moving[-1] + 1]
    assert abs(stop[1] - 4.0) <= 1e-3 + 1e-12 and abs(stop[3] - 1.0) <= 1e-3 + 1e-12


def test_a_stribeck_law_that_is_not_monotone_is_loop_transformed():
    rotor = hysim.LureInclusion("disc", A=[[0, 1], [-1, -0.1]], G=[0, 1], H=[0, 1], B=[0, 1], u=[0.3],
                                laws=[hysim.laws.stribeck(0.2, T1=0.1, T2=-0.1, w1=5, w2=1, viscous=0.01)])
    (report,) = rotor.monotonicity()
    assert not report["monotone"] and report["most_negative_slope"] < 0
    run = rotor.simulate(x0=[0, 1], t_end=5, h=1e-3)
    assert run.ok
    (lt,) = run.loop_transformation
    assert lt["m"] <= report["most_negative_slope"] and lt["transformed_monotone"]
    assert run.state_names == ["x1", "x2"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(A=[[0, 1]], G=[0, 1], H=[0, 1]), "A must be square"),
        (dict(A=[[0, 1], [0, 0]], G=[0, 0], H=[0, 1]), "full column rank"),
        (dict(A=[[0, 1], [0, 0]], G=[0, 1], H=[0, 1, 2]), "H is 1x3"),
        (dict(A=[[0, 1], [0, 0]], G=[0, 1], H=[0, 1], laws=[]), "one set-valued law per column of G"),
        (dict(A=[[0, 1], [0, 0]], G=[0, 1], H=[0, 1], B=[0, 1], u=[1, 2]), "u has 2 entries; B has 1 columns"),
        (dict(A=[[0, 1], [0, np.nan]], G=[0, 1], H=[0, 1]), "A"),
        (dict(A=[[0, 1], [0, 0]], G=[0, 1], H=[0, 1], states=["x"]), "1 state names for A of size 2"),
    ],
)
def test_a_malformed_inclusion_is_refused_when_made(kwargs, message):
    kwargs.setdefault("laws", [hysim.laws.sign()])
    with pytest.raises(ValueError, match=message):
        hysim.LureInclusion("bad", **kwargs)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: hysim.laws.sign(1, -1), "need lower < upper"),
        (lambda: hysim.laws.saturation(gain=-1), "gain"),
        (lambda: hysim.laws.stribeck(static_level=0), "Ts"),
        (lambda: hysim.laws.stribeck(static_level=math.nan), "finite"),
        (lambda: block().simulate(x0=[0.0]), "--x0"),
        (lambda: block().simulate(x0=[0.0, 1.0], h=-1), "--h: must be > 0"),
        (lambda: block().simulate(x0=[0.0, 1.0], solver="moreau-jean"), "--solver moreau-jean needs a mechanical model"),
        (lambda: block().simulate(x0=[0.0, 1.0], solver="event", h=0.1), "--h does not apply"),
    ],
)
def test_bad_laws_and_runs_are_named(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def oscillator_with_friction():
    # m x'' = -k x - c x' - Fc Sign(x') + u, position measured: y = x.
    return hysim.LureInclusion("oscillator", A=[[0, 1], [-4.0, -0.2]], G=[0, 1], H=[0, 1], C=[[1, 0]], B=[0, 1], u=[0.3],
                               laws=[hysim.laws.sign(-0.5, 0.5)], states=["x", "v"])


def test_a_lure_observer_for_ones_own_inclusion_is_designed_certified_and_run():
    plant = oscillator_with_friction()
    d = plant.design_observer()
    assert d["feasible"] and d["certificate"]["passed"] and d["certificate"]["alpha"] > 0
    assert d["certificate"]["max_eig_lmi"]["(14)"] <= 1e-9 * d["certificate"]["lmi_scale"]["(14)"]
    assert d["loop_slope"] == 0.0  # the relay is monotone: no loop transformation
    obs = plant.observe(d, x0=[1.0, 0.0], xhat0=[0.0, 0.5], t_end=10, h=1e-3)
    assert obs.bound_holds and obs.max_error_to_bound_ratio <= 1.0
    assert obs.error_norm_sq[0] == pytest.approx(1.25)
    assert obs.error_norm_sq[-1] < 1e-3 * obs.error_norm_sq[0]
    with pytest.raises(ValueError, match="not certified"):
        plant.observe({"feasible": False, "message": "no"}, x0=[1.0, 0.0], xhat0=[0.0, 0.0])
    with pytest.raises(ValueError, match="objective 'fastest'"):
        plant.design_observer(objective="fastest")


def test_a_run_streams_into_recording_sinks(tmp_path):
    steps, changes = [], []
    summary = block().stream(x0=[0.0, 2.0], t_end=5, h=1e-3, every=100, on_step=lambda t, x: steps.append((t, x.copy())),
                             on_phase_change=lambda t, i, a, b, x: changes.append((t, i, a, b)),
                             samples_csv=str(tmp_path / "s.csv"), events_csv=str(tmp_path / "e.csv"))
    assert summary["status"] == "reached_end_time" and summary["steps"] == 5000
    assert len(steps) == 50 and steps[-1][0] == pytest.approx(5.0)
    assert [(round(t, 3), i, a, b) for t, i, a, b in changes] == [(4.001, 0, "slip+", "stick")]
    # The same run as simulate() gives: the same final state, the same phase change.
    run = block().simulate(x0=[0.0, 2.0], t_end=5, h=1e-3)
    assert np.array_equal(summary["final_state"], run.x[-1])
    assert run.events[0]["t"] == pytest.approx(changes[0][0], abs=1e-12)
    rows = (tmp_path / "s.csv").read_text().strip().split("\n")
    assert len(rows) >= 50 and (tmp_path / "e.csv").read_text().count("\n") >= 1

    def stop(t, x):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        block().stream(x0=[0.0, 2.0], t_end=5, on_step=stop)
    with pytest.raises(ValueError, match="every must be >= 0"):
        block().stream(x0=[0.0, 2.0], every=-1)
