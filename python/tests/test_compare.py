"""hysim.compare and hysim.observed_order: two runs of any paradigms compared by the library's
measures, here Moreau time-stepping against the event-driven stick/slip automaton of the same
inclusion (belt friction), as examples/paradigms.cpp does in C++."""
import numpy as np
import pytest

import hysim

GRID = np.arange(101) * 0.1  # 0.1 k: the runs record 0.3 as 0.3, linspace makes 0.30000000000000004
TOL = 1e-9  # a grid time matches a sample within 1e-9 s (the steps accumulate rounding)


@pytest.fixture(scope="module")
def reference():
    return hysim.simulate("belt-friction", solver="event", t_end=10, rtol=1e-12, atol=1e-14, output_interval=0.01)


def test_moreau_converges_to_the_event_driven_run_at_first_order(reference):
    hs, errors = [4e-3, 2e-3, 1e-3], []
    for h in hs:
        run = hysim.simulate("belt-friction", solver="moreau", h=h, t_end=10)
        c = hysim.compare(run, reference, times=GRID, time_tolerance=TOL, skip_near_events=5 * h)
        assert c["events"]["complete"] and c["events"]["same_sequence"]
        assert c["events"]["max_gap"] < 20 * h
        assert c["state_error"]["compared"] > 50
        errors.append(c["state_error"]["max"])
    order = hysim.observed_order(hs, errors)
    assert 0.8 < order["fitted"] < 1.2, order
    assert len(order["pairwise"]) == 2


def test_a_run_compared_with_itself_has_no_error(reference):
    c = hysim.compare(reference, reference, times=GRID, time_tolerance=TOL)
    assert c["final_state_error"] == 0.0 and c["state_error"]["max"] == 0.0
    assert c["events"]["max_gap"] == 0.0 and c["events"]["complete"]
    assert [(p[0], p[1]) for p in c["events"]["pairs"]] == [(k, k) for k in range(len(reference.events))]


def test_missed_and_extra_events_are_listed(reference):
    short = hysim.simulate("belt-friction", solver="event", t_end=5, rtol=1e-12, atol=1e-14)
    c = hysim.compare(short, reference)
    missed = [reference.events[k]["t"] for k in c["events"]["unmatched_reference"]]
    assert missed and all(t > 5 for t in missed) and not c["events"]["unmatched_run"]


def test_bad_comparisons_are_refused(reference):
    room = hysim.simulate("thermostat", t_end=1)  # one state against belt friction's two
    with pytest.raises(hysim.ArgumentError, match="must be a hysim.Run"):
        hysim.compare(reference, {"t": []})
    with pytest.raises(hysim.ArgumentError, match="states have 1 and 2 entries"):
        hysim.compare(room, reference)
    with pytest.raises(hysim.ArgumentError, match="two or more"):
        hysim.observed_order([1e-3], [1e-2])
