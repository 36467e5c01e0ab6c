"""hysim.LagrangianSystem: a nonlinear mechanical system written as Python functions, run by
Moreau-Jean: the pendulum against a wall gives the catalogue's pendulum-wall run (written in C++)
to rounding, its first impact where the energy says, and a malformed system is named."""
import math

import numpy as np
import pytest

import hysim

L, G, WALL, E = 1.0, 9.81, 0.3, 0.7


def pendulum(**changes):
    spec = dict(name="pendulum", dofs=1, contacts=1, mass=lambda q: [[L * L]], force=lambda t, q, v: [-G * L * math.sin(q[0])],
                gaps=lambda q: [L * math.sin(WALL) - L * math.sin(q[0])], gradients=lambda q: [[-L * math.cos(q[0])]],
                restitution=[E], coordinates=["theta"], contact_names=["wall"])
    spec.update(changes)
    return hysim.LagrangianSystem(**spec)


def test_the_python_pendulum_is_the_catalogue_s():
    mine = pendulum().simulate(x0=[-0.8, 0.0], t_end=5, h=1e-3)
    theirs = hysim.simulate("pendulum-wall", t_end=5, h=1e-3)
    assert mine.ok and mine.solver == "moreau-jean"
    assert len(mine.events) == len(theirs.events)
    assert [e["t"] for e in mine.events] == pytest.approx([e["t"] for e in theirs.events], abs=1e-12)
    assert np.allclose(mine.x, theirs.x, rtol=0, atol=1e-9)


def test_the_first_impact_speed_follows_from_the_energy():
    # From rest at -0.8 rad to the wall at 0.3 rad: omega^2 / 2 = g (cos 0.3 - cos(-0.8)) / L.
    run = pendulum().simulate(x0=[-0.8, 0.0], t_end=1.0, h=1e-4)
    impact = next(e for e in run.events if e["guard"] == "impact")
    expected = math.sqrt(2 * G * (math.cos(WALL) - math.cos(-0.8)) / L)
    assert impact["x_minus"]["theta_dot"] == pytest.approx(expected, rel=2e-3)
    assert impact["x_plus"]["theta_dot"] == pytest.approx(-E * impact["x_minus"]["theta_dot"], rel=1e-9)


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(mass=lambda q: [[-1.0]]), "positive definite"),
        (dict(mass=lambda q: [[1.0, 0.0]]), "mass\\(q\\) returned"),
        (dict(gaps=lambda q: [0.1, 0.2]), "gaps\\(q\\) returned"),
        (dict(gradients=5), "gradients must be a function of q"),
        (dict(restitution=[1.5]), "restitution"),
        (dict(coordinates=["a", "b"]), "2 coordinate names for 1 degrees of freedom"),
    ],
)
def test_a_malformed_system_is_named(changes, message):
    with pytest.raises(ValueError, match=message):
        pendulum(**changes).simulate(x0=[-0.8, 0.0], t_end=0.01)


def test_a_python_error_in_a_force_ends_the_run_with_it():
    def force(t, q, v):
        if t > 0.1:
            raise RuntimeError("motor stalled")
        return [-G * math.sin(q[0])]

    with pytest.raises(RuntimeError, match="motor stalled"):
        pendulum(force=force).simulate(x0=[-0.8, 0.0], t_end=1, h=1e-3)
