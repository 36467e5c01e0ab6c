"""hysim.plot draws what it says: one line per flow of each state, the jumps marked, the bound
beside the error, one colour per mode of the beam's error dynamics."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import hysim  # noqa: E402
import hysim.plot  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_an_arc_has_a_line_per_flow_and_a_mark_per_jump():
    run = hysim.simulate("bouncing-ball", t_end=2, output_interval=0.01)
    ax = hysim.plot.arc(run)
    flows = len(run.events) + 1
    assert len(ax.lines) == 2 * flows + len(run.events)  # h and v per flow, one vertical per jump
    # No line crosses a jump: each flow's line ends where the next begins, at the jump's time.
    h_lines = [line for line in ax.lines if line.get_color() == "C0"]
    assert len(h_lines) == flows
    for line, ev in zip(h_lines, run.events):
        assert line.get_xdata()[-1] == ev["t"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["h", "v"]


def test_a_phase_portrait_dashes_the_jumps():
    run = hysim.simulate("bouncing-ball", t_end=2, output_interval=0.01)
    ax = hysim.plot.phase(run, "h", "v")
    dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
    assert len(dashed) == len(run.events)
    for line, ev in zip(dashed, run.events):
        assert list(line.get_ydata()) == [ev["x_minus"]["v"], ev["x_plus"]["v"]]


def test_the_error_against_its_bound_and_the_four_modes(tmp_path):
    beam = hysim.observe("beam", t_end=0.5)
    ax = hysim.plot.error_modes(beam)
    assert sorted(t.get_text() for t in ax.get_legend().get_texts()) == sorted(set(beam.error_mode))
    assert sum(len(line.get_xdata()) for line in ax.lines) == len(beam.t)
    rotor = hysim.observe("rotor", t_end=5)
    ax = hysim.plot.error(rotor)
    assert len(ax.lines) == 2 and np.array_equal(ax.lines[1].get_ydata(), rotor.bound)
    ax.figure.savefig(tmp_path / "error.png")
    assert (tmp_path / "error.png").stat().st_size > 1000
