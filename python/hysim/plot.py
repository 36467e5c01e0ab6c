"""Plots of hysim runs with matplotlib (imported when a plot is drawn, not with hysim).

    import hysim, hysim.plot
    run = hysim.simulate("bouncing-ball", output_interval=0.01)
    hysim.plot.arc(run)                          # the state against t, jumps marked
    hysim.plot.phase(run, "h", "v")              # a phase portrait, jumps dashed
    obs = hysim.observe("beam")
    hysim.plot.error(obs)                        # e'e against the certified bound, log scale
    hysim.plot.error_modes(obs)                  # e_o coloured by the error dynamics' mode (eq. 3)

Each function draws into ``ax`` (a new figure's axes if None) and returns the axes.
"""


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def _flows(run):
    """Index ranges of the arc's flows: a jump is two samples at one time with j counting up."""
    start = 0
    for i in range(1, len(run.t)):
        if run.j[i] != run.j[i - 1]:
            yield start, i
            start = i
    if len(run.t):
        yield start, len(run.t)


def arc(run, states=None, ax=None):
    """The hybrid arc: each state in ``states`` (default all) against t, one line per flow (no line
    drawn through a jump), the jumps marked by dotted verticals."""
    ax = _axes(ax)
    names = states or run.state_names
    for k, name in enumerate(names):
        column = run[name]
        colour = "C{}".format(k % 10)
        for first, (a, b) in enumerate(_flows(run)):
            ax.plot(run.t[a:b], column[a:b], color=colour, label=name if first == 0 else None)
    for e in run.events:
        ax.axvline(e["t"], color="0.7", linestyle=":", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_title("{} ({}): {} events".format(run.report.get("model"), run.report.get("solver"), len(run.events)))
    ax.legend()
    return ax


def phase(run, x, y, ax=None):
    """A phase portrait of state ``y`` against state ``x``: flows solid, jumps dashed."""
    ax = _axes(ax)
    cx, cy = run[x], run[y]
    for a, b in _flows(run):
        ax.plot(cx[a:b], cy[a:b], color="C0")
        if a > 0:
            ax.plot([cx[a - 1], cx[a]], [cy[a - 1], cy[a]], color="C3", linestyle="--", linewidth=0.8)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    return ax


def error(observation, ax=None):
    """The estimation error e'e against the certified bound, on a log scale."""
    ax = _axes(ax)
    ax.semilogy(observation.t, observation.error_norm_sq, label="e'e")
    if len(observation.bound) and max(observation.bound) > 0:
        ax.semilogy(observation.t, observation.bound, "k--", label="certified bound")
    ax.set_xlabel("t [s]")
    ax.legend()
    return ax


def error_modes(observation, ax=None):
    """The beam's output error e_o against t, each sample coloured by the mode of the error dynamics
    ("plant|observer": the four modes of eq. (3))."""
    ax = _axes(ax)
    modes = sorted(set(observation.error_mode))
    for k, m in enumerate(modes):
        mask = observation.error_mode == m
        ax.plot(observation.t[mask], observation.e_o[mask], ".", markersize=2, color="C{}".format(k), label=m)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("e_o [m]")
    ax.legend(title="plant|observer", markerscale=6)
    return ax
