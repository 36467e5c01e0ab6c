"""hysim.PwlSystem: a PWL plant of one's own from numpy matrices, its observer gains designed by the
LMIs (4a)-(4b) with the certificate re-checked, the gains verified, plant and observer run both ways
with e'e under the certified bound: the C++ example examples/pwl_observer.cpp, from Python, with the
same numbers; and the checks that refuse a malformed plant."""
import numpy as np
import pytest

import hysim

CAP, LIND, RES, G_BLOCK, G_CONDUCT = 1.0, 1.0, 0.5, 0.2, 2.0


def rlc():
    A1 = [[-G_BLOCK / CAP, -1 / CAP], [1 / LIND, -RES / LIND]]
    A2 = [[-G_CONDUCT / CAP, -1 / CAP], [1 / LIND, -RES / LIND]]
    return hysim.PwlSystem(A=[A1, A2], B=[[1 / CAP], [0]], C=[[0, 1]], H=[1, 0])


@pytest.fixture(scope="module")
def design():
    return rlc().design_observer()


def test_the_design_is_the_cpp_example_s(design):
    # examples/pwl_observer.cpp prints alpha = 7.69731 1/s, L1 = [29.4344, 7.4499]', L2 = [29.4166, 7.4479]'.
    assert design["feasible"] and design["certificate"]["passed"]
    assert design["certificate"]["alpha"] == pytest.approx(7.69731, rel=1e-5)
    assert design["gains"]["L1"] == pytest.approx([29.4344, 7.4499], abs=1e-4)
    assert design["gains"]["L2"] == pytest.approx([29.4166, 7.4479], abs=1e-4)
    # The re-check's LMIs are negative semidefinite up to their scale's rounding.
    for name, eig in design["certificate"]["max_eig_lmi"].items():
        assert eig <= 1e-12 * design["certificate"]["lmi_scale"][name]


def test_plant_and_observer_run_both_ways_under_the_bound(design):
    plant = rlc()
    source = hysim.Sine([2.0], 2.0 / (2 * np.pi))  # 2 sin(2 t) A, as in the C++ example
    obs = plant.observe(design, x0=[1.0, 0.0], xhat0=[-1.0, 0.5], t_end=10, u=source, h=0.01)
    # The certificate covers the continuous observer (2): every sample under the bound, and the
    # error gone to rounding by t = 10 s (the C++ example prints 4.9e-32).
    assert obs.bound_holds and obs.max_error_to_bound_ratio <= 1.0 and np.all(np.isfinite(obs.bound))
    assert obs.plant_switches >= 2 and obs.observer_switches >= 2
    assert obs.error_norm_sq[-1] < 1e-20
    assert set(obs.error_mode) <= {"mode1|mode1", "mode1|mode2", "mode2|mode1", "mode2|mode2"}
    assert np.allclose(obs.error_norm_sq, np.sum((obs.xhat - obs.x) ** 2, axis=1), rtol=1e-12, atol=1e-300)
    # Sampled, the observer holds u and y between samples: with the sine input its error settles at
    # O(h) instead of 0 (e'e falls 4x per halving of h), and with a constant input it goes to 0.
    late = []
    for h in (1e-3, 5e-4):
        sampled = plant.observe(design, x0=[1.0, 0.0], xhat0=[-1.0, 0.5], t_end=10, u=source, integration="sampled", h=h)
        late.append(sampled.error_norm_sq[-1])
    assert 3.5 < late[0] / late[1] < 4.5
    steady = plant.observe(design, x0=[1.0, 0.0], xhat0=[-1.0, 0.5], t_end=10, u=[0.0], integration="sampled", h=1e-3)
    assert steady.error_norm_sq[-1] < 1e-12


def test_the_designed_gains_verify_and_poor_ones_do_not(design):
    ok = rlc().verify_gains(design)
    assert ok["feasible"] and ok["certificate"]["mu"] > 0
    bad = rlc().verify_gains([[-5.0, 0.0], [-5.0, 0.0]])
    assert not bad["feasible"]


def test_inputs_constant_and_python_callable_give_the_same_run(design):
    plant = rlc()
    a = plant.observe(design, x0=[1.0, 0.0], xhat0=[0.0, 0.0], t_end=2, u=[0.5])
    b = plant.observe(design, x0=[1.0, 0.0], xhat0=[0.0, 0.0], t_end=2, u=lambda t: [0.5])
    assert np.allclose(a.x[-1], b.x[-1], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: hysim.PwlSystem(A=[[[0, 1], [0, 0]]], C=[[1, 0]], H=[1, 0]), "H is the one plane of two modes"),
        (lambda: hysim.PwlSystem(A=[[[0, 1], [0, 0]], [[0, 1], [1, 0]]], C=[[1, 0]], H=[0, 1]), "discontinuous"),
        (lambda: hysim.PwlSystem(A=[[[0, 1], [0, 0]], [[0, 1], [0, 0]]], C=[[1, 0, 0]], H=[1, 0]), "C"),
        (lambda: rlc().verify_gains([[1.0, 2.0]]), "1 matrices for 2 modes"),
        (lambda: rlc().observe([[1, 2], [1, 2]], x0=[1.0], xhat0=[0.0, 0.0]), "x0 has 1"),
        (lambda: rlc().observe([[1, 2], [1, 2]], x0=[1.0, 0.0], xhat0=[0.0, 0.0], integration="both"), "neither monolithic nor sampled"),
        (lambda: rlc().observe([[1, 2], [1, 2]], x0=[1.0, 0.0], xhat0=[0.0, 0.0], u=[1.0, 2.0]), "u: 2 entries"),
        (lambda: rlc().observe({"feasible": False, "message": "no"}, x0=[1.0, 0.0], xhat0=[0.0, 0.0]), "not certified"),
        (lambda: rlc().design_observer(objective="fastest"), "fastest"),
        (lambda: rlc().design_observer(mu=0.1, objective="decay"), "cannot fix it"),
    ],
)
def test_a_malformed_plant_or_request_is_refused(make, message):
    with pytest.raises(ValueError, match=message):
        make()
