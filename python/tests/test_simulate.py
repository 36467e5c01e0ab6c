"""hysim.simulate(): the bouncing ball against its closed form, the same numbers as `hysim simulate
--json`, time-stepping runs, and bad input refused with the library's message."""
import math

import numpy as np
import pytest

import hysim


def test_the_ball_against_its_closed_form():
    g, e, h0 = 9.81, 0.8, 1.0
    run = hysim.simulate("bouncing-ball", t_end=3.5, params={"restitution": e}, output_interval=0.01)
    assert run.ok and run.status == "reached_end_time"
    impacts = [ev for ev in run.events if ev["guard"] == "impact"]
    # Impact k at t_k = t_1 (1 + 2 e (1 - e^(k-1)) / (1 - e)), with speed e^(k-1) sqrt(2 g h0) before it.
    t1, v1 = math.sqrt(2 * h0 / g), math.sqrt(2 * g * h0)
    assert len(impacts) == 9  # t_9 = 3.45 s, t_10 = 3.57 s
    for k, ev in enumerate(impacts):
        t_k = t1 * (1 + 2 * e * (1 - e**k) / (1 - e))
        assert ev["t"] == pytest.approx(t_k, rel=1e-7, abs=1e-9)
        assert ev["x_minus"]["v"] == pytest.approx(-v1 * e**k, rel=1e-6)
        assert ev["x_plus"]["v"] == pytest.approx(v1 * e ** (k + 1), rel=1e-6)
    # Between impacts the samples lie on the free flight h = h0 - g t^2 / 2 (before the first).
    before = run.t < t1
    assert np.allclose(run["h"][before], h0 - g * run.t[before] ** 2 / 2, atol=1e-7)
    # j counts the jumps; each jump is two samples at one time.
    assert run.j[0] == 0 and run.j[-1] == len(run.events)
    assert np.all(np.diff(run.t) >= 0)
    assert set(run.mode) <= set(run.mode_names)


def test_the_same_numbers_as_the_command(cli):
    run = hysim.simulate("bouncing-ball", t_end=2, params={"restitution": 0.7, "gravity": 1.62}, x0=[2.0, 0.5], rtol=1e-9)
    code, printed = cli("simulate", "bouncing-ball", "--t-end", "2", "--param", "restitution=0.7", "--param", "gravity=1.62",
                        "--x0", "2,0.5", "--rtol", "1e-9")
    assert code == 0
    for key in ("status", "t_final", "final_state", "jumps", "steps", "events", "parameters", "initial_state", "accumulations"):
        assert run.report[key] == printed[key], key


def test_a_moreau_run_matches_the_command(cli):
    run = hysim.simulate("belt-friction", solver="moreau", h=2e-3, theta=0.5, t_end=3)
    code, printed = cli("simulate", "belt-friction", "--solver", "moreau", "--h", "2e-3", "--theta", "0.5", "--t-end", "3")
    assert code == 0
    for key in ("status", "t_final", "final_state", "final_mode", "jumps", "steps", "events", "phases"):
        assert run.report[key] == printed[key], key
    # Every step is a sample: t_end / h steps, plus one sample before and after each phase change.
    assert len(run.t) == 1500 + 1 + len(run.events)


def test_a_circuit_and_a_mechanical_model_by_time_stepping():
    bridge = hysim.simulate("diode-bridge")
    assert bridge.ok and bridge.solver == "moreau" and len(bridge.events) > 0
    assert all("->" in ev["guard"] for ev in bridge.events)
    cradle = hysim.simulate("newton-cradle", solver="moreau-jean", h=1e-3, t_end=0.5, output_interval=0.01)
    assert cradle.ok and cradle.x.shape[1] == len(cradle.state_names)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"model": "nope"}, "unknown model 'nope'"),
        ({"model": "bouncing-ball", "h": 1e-3}, "--h does not apply"),
        ({"model": "bouncing-ball", "t_end": -1}, "--t-end: the run starts at t = 0"),
        ({"model": "bouncing-ball", "t_end": float("nan")}, "--t-end: 'nan' is not a finite number"),
        ({"model": "bouncing-ball", "x0": [1.0]}, "--x0"),
        ({"model": "bouncing-ball", "x0": [1.0, float("inf")]}, "not a finite number"),
        ({"model": "bouncing-ball", "x0": [-1.0, 0.0]}, "below the floor"),
        ({"model": "bouncing-ball", "params": {"restitution": 1.5}}, "restitution"),
        ({"model": "bouncing-ball", "params": {"mass": 1}}, "mass"),
        ({"model": "bouncing-ball", "params": {"gravity": "heavy"}}, "gravity: expected numbers"),
        ({"model": "bouncing-ball", "solver": "rk4"}, "--solver: 'rk4' is not one of"),
        ({"model": "bouncing-ball", "method": "euler"}, "--method: 'euler'"),
        ({"model": "bouncing-ball", "rtol": True}, "rtol: a number or a word"),
        ({"model": "bouncing-ball", "rtol": [1e-6]}, "rtol: expected a number or a string"),
        ({"model": "bouncing-ball", "max_jumps": -3}, "--max-jumps"),
        ({"model": "bouncing-ball", "banana": 1}, "unknown option 'banana'"),
        ({"model": "diode-bridge", "solver": "event"}, "time-stepping only"),
        ({"model": "belt-friction", "solver": "moreau", "h": 0}, "--h: must be > 0"),
        ({"model": 3}, "model: a catalogue name"),
        ({"model": "bouncing-ball", "progress": 5}, "progress: must be callable"),
    ],
)
def test_bad_input_raises_the_library_message(kwargs, message):
    with pytest.raises((hysim.ArgumentError, hysim.ModelError), match=message.replace("(", r"\(").replace("[", r"\[")):
        hysim.simulate(**kwargs)


def test_an_argument_error_is_a_value_error():
    assert issubclass(hysim.ArgumentError, ValueError)
    assert issubclass(hysim.ModelError, ValueError)


def test_a_run_that_fails_says_so():
    run = hysim.simulate("bouncing-ball", t_end=5, max_steps=3)
    assert not run.ok
    assert run.status == "solver_failure"
    assert run.message


def test_a_state_by_an_unknown_name():
    run = hysim.simulate("bouncing-ball", t_end=0.1)
    with pytest.raises(KeyError, match="states: h, v"):
        run["height"]
