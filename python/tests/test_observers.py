"""hysim.observe() and hysim.design(): the paper's two observers from Python, checked against their
own arrays (the beam's settling time by its definition, the rotor's stick-slip cycle, e'e within the
certified bound) and against `hysim observe --json` / `hysim design --json`."""
import numpy as np
import pytest

import hysim


@pytest.fixture(scope="module")
def beam():
    return hysim.observe("beam", mode="sampled")


@pytest.fixture(scope="module")
def rotor():
    return hysim.observe("rotor")


def test_the_beam_settles_as_the_readme_says(beam):
    # Settling time (README): the last t where |e_o| > 1 % of its peak; 0.72 s sampled.
    e = np.abs(beam.e_o)
    settling = beam.t[np.nonzero(e > 0.01 * e.max())[0][-1]]
    assert settling == beam.settling_time_s
    assert abs(settling - 0.72) <= 0.005
    assert np.allclose(beam.e_o, beam.yhat - beam.y)


def test_the_beam_visits_the_four_modes_of_its_error_dynamics(beam):
    # Eq. (3): plant and observer each in one of two modes, so the error dynamics has four.
    assert set(beam.error_mode) == {"mode1|mode1", "mode1|mode2", "mode2|mode1", "mode2|mode2"}


def test_the_rotor_error_stays_within_its_certified_bound(rotor):
    assert rotor.gains_certified and rotor.bound_holds
    assert np.all(rotor.error_norm_sq <= rotor.bound * (1 + 1e-9) + 1e-24)
    assert np.allclose(rotor.error_norm_sq, np.sum((rotor.xhat - rotor.x) ** 2, axis=1), rtol=1e-12, atol=1e-300)


def test_the_rotor_limit_cycle_from_its_arrays(rotor):
    # The set-valued friction acts on the lower disc's speed x3 (eq. 9): the Moreau plant sticks
    # exactly, so a stick phase is a run of samples with x3 == 0.
    v = rotor.x[:, 2]
    stuck = v == 0.0
    entries = rotor.t[1:][stuck[1:] & ~stuck[:-1]]
    if stuck[0]:
        entries = np.concatenate([[rotor.t[0]], entries])
    assert list(entries) == pytest.approx(rotor.stick_slip["stick_entries_s"], abs=1e-12)
    # README: the monolithic run's cycle is 4.460 s with 0.775 s of stick (its 1 ms steps).
    assert entries[-1] - entries[-2] == pytest.approx(4.460, abs=5e-4)


def test_observe_matches_the_command(cli, rotor):
    code, printed = cli("observe", "rotor")
    assert code == 0
    for key in ("bound", "error_norm_sq_at", "stick_slip", "gain_values", "max_error_to_bound_ratio", "findings"):
        assert rotor.report[key] == printed[key], key


def test_design_matches_the_command_and_its_gains_run(cli):
    d = hysim.design("rotor")
    code, printed = cli("design", "rotor")
    assert code == 0 and d["feasible"]
    for key in ("gains", "certificate", "bound", "problem"):
        assert d[key] == printed[key], key
    assert d["certificate"]["passed"] and d["certificate"]["alpha"] > 0
    assert max(d["certificate"]["max_eig_lmi"].values()) < 0
    run = hysim.observe("rotor", gains=d, t_end=5)
    assert run.gains_certified and run.bound_holds


def test_the_paper_beam_gains_fail_the_lmis():
    d = hysim.design("beam", verify_paper=True)
    assert not d["feasible"]
    assert d["status"]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: hysim.observe("drill"), "drill"),
        (lambda: hysim.observe("beam", mode="both"), "neither monolithic nor sampled"),
        (lambda: hysim.observe("beam", h=-1), "h"),
        (lambda: hysim.observe("beam", t_end=float("nan")), "not a finite number"),
        (lambda: hysim.observe("beam", gains="/no/such/file.json"), "file.json"),
        (lambda: hysim.design("beam", nu=0.1), "--nu belongs to the rotor"),
        (lambda: hysim.design("rotor", objective="fastest"), "fastest"),
        (lambda: hysim.design("rotor", nu="x"), "nu: expected numbers"),
        (lambda: hysim.design("rotor", nu=0.1, objective="decay"), "cannot fix it"),
    ],
)
def test_bad_observer_input_raises(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_the_beam_with_designed_gains_is_held_to_its_certified_bound():
    obs = hysim.observe("beam", gains="designed", t_end=0.5)
    assert obs.gains_certified and obs.report["bound"]["rate"] > 0  # obs.bound: the bound at each sample
    assert np.all(np.isfinite(obs.bound)) and np.all(obs.error_norm_sq <= obs.bound)
    assert obs.bound_holds and obs.max_error_to_bound_ratio <= 1.0
