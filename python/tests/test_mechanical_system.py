"""hysim.MechanicalSystem: a mechanical system with contacts from numpy matrices, run by the three
strategies: the ball written by hand gives the catalogue's bouncing-ball run exactly, a block with
Coulomb friction stops where the closed form says, and malformed data are refused."""
import math

import pytest

import hysim


def ball(e=0.8):
    return hysim.MechanicalSystem("ball", M=[[1.0]], f0=[-9.81], W=[[1.0]], g0=[0.0], restitution=[e], coordinates=["h"],
                                  contact_names=["floor"])


def test_the_ball_by_hand_is_the_catalogue_s_ball():
    mine = ball().simulate(x0=[1.0, 0.0], t_end=5)
    theirs = hysim.simulate("bouncing-ball", t_end=5)
    assert mine.ok and mine.state_names == ["h", "h_dot"]
    assert [e["t"] for e in mine.events] == [e["t"] for e in theirs.events]
    assert mine.accumulations == theirs.accumulations
    # Zeno completed at t_inf = t1 (1 + e)/(1 - e), t1 = sqrt(2 h0 / g).
    assert mine.accumulations[0]["t_inf"] == pytest.approx(math.sqrt(2 / 9.81) * 9, rel=1e-6)


def test_the_three_strategies_agree_on_the_ball():
    event = ball().simulate(x0=[1.0, 0.0], t_end=2)
    stepped = ball().simulate(x0=[1.0, 0.0], t_end=2, solver="moreau-jean", h=1e-4)
    hybrid = ball().simulate(x0=[1.0, 0.0], t_end=2, solver="hybrid")
    assert hybrid.final_state["h"] == pytest.approx(event.final_state["h"], abs=1e-9)
    assert stepped.final_state["h"] == pytest.approx(event.final_state["h"], abs=2e-3)


def test_a_block_with_coulomb_friction_stops_at_v0_squared_over_2_mu_g():
    mu, g, v0 = 0.5, 9.81, 3.0
    block = hysim.MechanicalSystem("block", M=[[1, 0], [0, 1]], f0=[0, -g], W=[[0], [1]], g0=[0], restitution=[0], friction=[mu],
                                   Wt=[[1], [0]], coordinates=["x", "y"])
    assert "only Moreau-Jean" in block.moreau_jean_only
    h = 1e-3
    run = block.simulate(x0=[0, 0, v0, 0], t_end=1, h=h)  # Moreau-Jean: the default with friction
    assert run.solver == "moreau-jean" and run.final_state["x_dot"] == 0.0
    assert abs(run.final_state["x"] - v0**2 / (2 * mu * g)) <= v0 * h
    with pytest.raises(hysim.ArgumentError, match="use --solver moreau-jean"):
        block.simulate(x0=[0, 0, v0, 0], solver="event")


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: hysim.MechanicalSystem("x", M=[[-1.0]], W=[[1.0]], g0=[0], restitution=[0.5]), "symmetric positive definite"),
        (lambda: hysim.MechanicalSystem("x", M=[[1.0]], W=[[0.0]], g0=[0], restitution=[0.5]), "zero"),
        (lambda: hysim.MechanicalSystem("x", M=[[1.0]], W=[[1.0]], g0=[0], restitution=[1.5]), "restitution"),
        (lambda: hysim.MechanicalSystem("x", M=[[1.0]], W=[[1.0]], g0=[0], restitution=[0.5], coordinates=["a", "b"]),
         "2 coordinate names for 1 degrees of freedom"),
        (lambda: ball().simulate(x0=[-1.0, 0.0]), "penetrates contact floor"),
        (lambda: ball().simulate(x0=[1.0]), "--x0"),
        (lambda: ball().simulate(x0=[1.0, 0.0], solver="moreau"), "--solver moreau needs"),
    ],
)
def test_malformed_systems_and_runs_are_named(make, message):
    with pytest.raises(ValueError, match=message):
        make()
