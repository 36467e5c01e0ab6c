"""hysim.HybridModel: a hybrid automaton written in Python, with Python callables or compiled Affine
maps, run by the event-driven engine: the ball against its closed form, both kinds of function giving
the same run, modes and invariants, and every mistake in a model named."""
import math

import numpy as np
import pytest

import hysim

G, E = 9.81, 0.8


def python_ball():
    ball = hysim.HybridModel("ball", states=["h", "v"], units=["m", "m/s"])
    ball.add_mode("flight", flow=lambda t, x, u: [x[1], -G])
    ball.add_transition("impact", "flight", "flight", guard=lambda t, x, u: x[0], direction="falling",
                        reset=lambda t, x, u: [0.0, -E * x[1]])
    return ball


def affine_ball():
    ball = hysim.HybridModel("ball", states=["h", "v"], units=["m", "m/s"])
    ball.add_mode("flight", flow=hysim.Affine(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, -G])))
    ball.add_transition("impact", "flight", "flight", guard=hysim.Affine(np.array([[1.0, 0.0]])), direction="falling",
                        reset=hysim.Affine(np.array([[0.0, 0.0], [0.0, -E]])))
    return ball


def test_a_python_ball_against_its_closed_form():
    run = python_ball().simulate(x0=[1.0, 0.0], t_end=2.5)
    assert run.ok and run.model == "ball"
    t1 = math.sqrt(2 / G)
    for k, ev in enumerate(run.events):
        assert ev["guard"] == "impact"
        assert ev["t"] == pytest.approx(t1 * (1 + 2 * E * (1 - E**k) / (1 - E)), rel=1e-7)
        assert ev["x_plus"]["v"] == pytest.approx(math.sqrt(2 * G) * E ** (k + 1), rel=1e-6)
    assert len(run.events) == 4  # the fifth impact is at 2.58 s
    assert run.python_calls > 100


def test_affine_pieces_give_the_same_run_without_entering_python():
    a = python_ball().simulate(x0=[1.0, 0.0], t_end=2.5, output_interval=0.01)
    b = affine_ball().simulate(x0=[1.0, 0.0], t_end=2.5, output_interval=0.01)
    assert b.python_calls == 0
    assert len(a.events) == len(b.events)
    for ea, eb in zip(a.events, b.events):
        assert ea["t"] == pytest.approx(eb["t"], rel=1e-12)
    assert np.allclose(a.x, b.x, rtol=1e-10, atol=1e-12)


def test_a_thermostat_with_invariants_starts_in_the_mode_its_state_admits():
    # Heater on below 21 degrees, off above 19: the band 19..21 is in both invariants, so there the
    # mode must be named.
    room = hysim.HybridModel("room", states=["T"], units=["degC"])
    room.add_mode("on", flow=lambda t, x, u: [0.5 * (30.0 - x[0])], invariant=lambda t, x, u: [21.0 - x[0]], invariant_dim=1)
    room.add_mode("off", flow=hysim.Affine(np.array([[-0.5]]), np.array([0.5 * 10.0])), invariant=hysim.Affine(np.array([[1.0]]), np.array([-19.0])))
    room.add_transition("too warm", "on", "off", guard=lambda t, x, u: x[0] - 21.0, direction="rising")
    room.add_transition("too cold", "off", "on", guard=hysim.Affine(np.array([[1.0]]), np.array([-19.0])), direction="falling")
    # T(t) = 30 - 15 exp(-t/2) reaches 21 at t = 2 ln(15/9). The event time's error follows the
    # tolerance: 1.7e-7 s at rtol = 1e-8, below 1e-9 s at rtol = 1e-11.
    run = room.simulate(x0=[15.0], t_end=20, rtol=1e-11, atol=1e-12)
    assert run.mode[0] == "on"
    assert run.events[0]["t"] == pytest.approx(2 * math.log(15 / 9), abs=1e-9)
    assert [e["to"] for e in run.events[:3]] == ["off", "on", "off"]
    with pytest.raises(hysim.ArgumentError, match="admitted by 2 modes"):
        room.simulate(x0=[20.0])
    assert room.simulate(x0=[20.0], mode="off", t_end=1).mode[0] == "off"


def one_mode(flow):
    m = hysim.HybridModel("m", states=["a", "b"])
    m.add_mode("only", flow=flow)
    return m


@pytest.mark.parametrize(
    "flow, message",
    [
        (lambda t, x, u: [1.0, 2.0, 3.0], "the flow of mode 'only' returned 3 values; expected 2"),
        (lambda t, x, u: "ab", "returned 'ab', not a sequence of 2 numbers"),
        (lambda t, x, u: None, "returned None"),
        (lambda t, x, u: [[1.0, 2.0]], "not a sequence of 2 numbers"),
    ],
)
def test_a_flow_that_returns_the_wrong_thing_is_named(flow, message):
    with pytest.raises(hysim.ArgumentError, match=message):
        one_mode(flow).simulate(x0=[1.0, 0.0])


def test_a_callable_that_raises_ends_the_run_with_its_exception():
    with pytest.raises(ZeroDivisionError):
        one_mode(lambda t, x, u: [1 / 0, 0.0]).simulate(x0=[1.0, 0.0])


def test_a_non_finite_flow_stops_the_run_and_says_where():
    run = one_mode(lambda t, x, u: [float("nan"), 0.0]).simulate(x0=[1.0, 0.0])
    assert not run.ok and run.status == "non_finite_state"
    assert "the flow of mode 'f'" not in run.message and "returned nan in component 0" in run.message


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: hysim.HybridModel("m", states=[]), "at least one"),
        (lambda: hysim.HybridModel("m", states=["a", "a"]), "'a' is given twice"),
        (lambda: hysim.HybridModel("m", states=["a"], units=["m", "s"]), "2 units for 1 states"),
        (lambda: hysim.Affine(np.ones((2, 2)), np.ones(3)), "c has 3 entries, M has 2 rows"),
        (lambda: hysim.Affine(np.array([[np.inf]])), "non-finite"),
        (lambda: one_mode(5), "expected a callable f\\(t, x, u\\) or hysim.Affine"),
        (lambda: one_mode(hysim.Affine(np.ones((3, 3)))), "Affine M is 3 x 3; expected 2 x 2"),
        (lambda: one_mode(lambda t, x, u: x).add_transition("t", "only", "only", guard=lambda t, x, u: x[0], direction="down"),
         "direction 'down'"),
        (lambda: one_mode(lambda t, x, u: x).simulate(x0=[1.0]), "--x0"),
        (lambda: one_mode(lambda t, x, u: x).simulate(x0=[1.0, float("nan")]), "not a finite number"),
        (lambda: one_mode(lambda t, x, u: x).simulate(x0=[1.0, 0.0], h=0.1), "--h does not apply"),
        (lambda: one_mode(lambda t, x, u: x).simulate(x0=[1.0, 0.0], mode="elsewhere"), "^mode: m: .*unknown mode 'elsewhere'"),
    ],
)
def test_every_mistake_in_a_model_is_named(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_a_transition_to_an_unknown_mode_is_refused_when_built():
    m = one_mode(lambda t, x, u: x)
    m.add_transition("out", "only", "nowhere", guard=lambda t, x, u: x[0])
    with pytest.raises(hysim.ModelError, match="unknown target mode 'nowhere'"):
        m.simulate(x0=[1.0, 0.0])


def test_a_persistent_run_in_pieces_gives_the_run_in_one_piece():
    whole = python_ball().simulate(x0=[1.0, 0.0], t_end=2.5)
    sim = python_ball().simulator(x0=[1.0, 0.0], t_end=2.5)
    assert sim.t == 0.0 and sim.mode == "flight" and sim.t_end == 2.5
    for t in (0.5, 1.0, 1.7, 2.5):
        step = sim.advance_to(t)
        assert step["status"] == "reached_end_time" and sim.t == t
        assert step["python_calls"] > 0
    pieces = sim.run()
    assert [e["t"] for e in pieces.events] == pytest.approx([e["t"] for e in whole.events], rel=1e-12)
    assert pieces.final_state["h"] == pytest.approx(whole.final_state["h"], rel=1e-9, abs=1e-12)
    assert sim.j == len(whole.events)
    with pytest.raises(hysim.ArgumentError):
        sim.advance_to(3.0)  # past the horizon


def test_a_persistent_run_restarts_from_a_state_set_between_calls():
    sim = python_ball().simulator(x0=[1.0, 0.0], t_end=5)
    sim.advance_to(0.2)
    sim.set_state([2.0, 0.0])  # lifted to 2 m at rest at t = 0.2
    sim.advance_to(5)
    first = sim.run().events[0]
    assert first["t"] == pytest.approx(0.2 + math.sqrt(2 * 2.0 / G), rel=1e-7)
    with pytest.raises(hysim.ArgumentError, match="1 entries; the state has 2"):
        sim.set_state([1.0])
    with pytest.raises(hysim.ArgumentError, match="non-finite"):
        sim.set_state([float("nan"), 0.0])


def test_an_input_reaches_flows_and_guards_as_u():
    # x' = u(t): with u = 2 sin(2 pi 0.5 t) (a hysim.Sine, compiled) x = (2/pi)(1 - cos(pi t)); the
    # guard x - 1 rises through 0 at cos(pi t) = 1 - pi/2, and the same run with u a Python function.
    crossing = math.acos(1 - math.pi / 2) / math.pi
    times = []
    for u in (hysim.Sine([2.0], 0.5), lambda t: [2.0 * math.sin(math.pi * t)]):
        m = hysim.HybridModel("driven", states=["x"], input_dim=1)
        m.add_mode("below", flow=lambda t, x, u: [u[0]])
        m.add_mode("above", flow=lambda t, x, u: [u[0]])
        m.add_transition("up", "below", "above", guard=lambda t, x, u: x[0] - 1.0, direction="rising")
        run = m.simulate(x0=[0.0], mode="below", t_end=1.0, u=u, rtol=1e-11, atol=1e-13)
        times.append(run.events[0]["t"])
    assert times[0] == pytest.approx(crossing, abs=1e-8)
    assert times[1] == pytest.approx(times[0], abs=1e-9)
    m = hysim.HybridModel("driven", states=["x"], input_dim=1)
    m.add_mode("only", flow=lambda t, x, u: [u[0]])
    with pytest.raises(hysim.ArgumentError, match="give its input u"):
        m.simulate(x0=[0.0])
    with pytest.raises(hysim.ArgumentError, match="u: the sine has 2 amplitudes"):
        m.simulate(x0=[0.0], u=hysim.Sine([1.0, 2.0], 1.0))
    with pytest.raises(hysim.ArgumentError, match="u: ball has no input"):
        python_ball().simulate(x0=[1.0, 0.0], u=[1.0])
