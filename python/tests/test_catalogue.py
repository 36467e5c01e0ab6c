"""hysim.models(): the catalogue the CLI lists, with parameters, defaults, units and state names."""
import pytest

import hysim


def test_every_model_has_its_tables():
    catalogue = hysim.models()
    names = [m["name"] for m in catalogue]
    assert len(names) == len(set(names))
    for required in ("bouncing-ball", "belt-friction", "diode-bridge", "newton-cradle", "thermostat"):
        assert required in names
    for m in catalogue:
        assert m["kind"] in ("hybrid automaton", "differential inclusion", "mechanical model", "complementarity system")
        assert m["solvers"], m["name"]
        assert len(m["x0"]) == len(m["states"]), m["name"]
        assert m["t_end"] > 0
        for p in m["parameters"]:
            assert set(p) == {"name", "default", "unit", "description"}


def test_the_ball_as_hysim_list_shows_it():
    ball = hysim.model("bouncing-ball")
    assert ball["kind"] == "mechanical model"
    assert ball["solvers"] == ["event", "moreau-jean", "hybrid"]
    defaults = {p["name"]: (p["default"], p["unit"]) for p in ball["parameters"]}
    assert defaults == {"gravity": (9.81, "m/s^2"), "restitution": (0.8, "")}
    assert [(s["name"], s["unit"]) for s in ball["states"]] == [("h", "m"), ("v", "m/s")]
    assert ball["x0"] == [1.0, 0.0]
    assert ball["t_end"] == 5.0


def test_a_circuit_runs_by_time_stepping_only():
    assert hysim.model("diode-bridge")["solvers"] == ["moreau"]


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(hysim.ArgumentError, match="unknown model 'nope'.*bouncing-ball"):
        hysim.model("nope")
