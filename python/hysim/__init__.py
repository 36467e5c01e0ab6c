"""hysim from Python: the model catalogue, simulation, the paper's observers and their design.

Every call runs the same compiled code as the ``hysim`` command, so the same arguments give the same
numbers, and bad input the same message (as :class:`ArgumentError`, a ``ValueError``)::

    import hysim
    run = hysim.simulate("bouncing-ball", t_end=3, params={"restitution": 0.8}, output_interval=0.01)
    run.t, run.x, run["h"]          # numpy arrays: times, states (one row per sample), a state by name
    run.events[0]                   # {"t": ..., "from": "free", "to": "free", "guard": "impact", ...}
    hysim.plot.arc(run)             # the hybrid arc with its jumps marked

Options are the command line's (``hysim simulate --help``) without the dashes and with ``_`` for ``-``:
``h``, ``theta``, ``rtol``, ``output_interval``, ``max_jumps``, ... Samples are recorded as ``--out`` records
them: event-driven runs at ``output_interval`` (0, the default: events and end points only), time-stepping
runs every round(output_interval / h) steps (every step by default).

The GIL is released while a run computes; Ctrl-C stops it within about 0.2 s (KeyboardInterrupt).
"""
import json as _json
import os as _os
import tempfile as _tempfile

import numpy as _np

from . import _hysim
from ._hysim import ArgumentError, ModelError

__all__ = ["ArgumentError", "ModelError", "Run", "Observation", "HybridModel", "Simulator", "Affine", "LureInclusion", "laws", "models", "model",
           "simulate", "observe", "design", "plot"]


def models():
    """The catalogue: one dict per model with ``name``, ``kind``, ``description``, ``solvers`` (the first
    is the default), ``parameters`` (``name``, ``default``, ``unit``, ``description``), ``states``
    (``name``, ``unit``), the default initial state ``x0`` and end time ``t_end``."""
    return _json.loads(_hysim.catalogue_json())


def model(name):
    """One model of :func:`models` by name; ArgumentError names the known ones if there is none."""
    catalogue = models()
    for m in catalogue:
        if m["name"] == name:
            return m
    raise ArgumentError("unknown model '{}' (models: {})".format(name, ", ".join(m["name"] for m in catalogue)))


class Run:
    """One simulation: the arrays of the hybrid arc and the report ``hysim simulate --json`` prints.

    ``t``, ``j`` (jump counter), ``mode`` (mode names), ``mode_id`` (their indices in ``mode_names``) have
    one entry per sample, ``x`` one row; ``run["name"]`` is a state column by name. ``report`` is the
    JSON object, whose keys are also attributes: ``status``, ``message``, ``events``, ``final_state``, ...
    """

    def __init__(self, raw):
        self.report = _json.loads(raw["json"])
        self.t = raw["t"]
        self.j = raw["j"]
        self.mode_id = raw["mode_id"]
        self.mode_names = list(raw["mode_names"])
        names = _np.array(self.mode_names, dtype=object) if self.mode_names else _np.array([], dtype=object)
        self.mode = names[self.mode_id] if len(self.mode_id) else _np.array([], dtype=object)
        self.x = raw["x"]
        self.state_names = list(raw["state_names"])
        self.text = raw["text"]
        self.ok = bool(raw["usable"])  # the run gave its documented outcome (the CLI's exit code 0)

    def __getitem__(self, name):
        try:
            return self.x[:, self.state_names.index(name)]
        except ValueError:
            raise KeyError("no state '{}' (states: {})".format(name, ", ".join(self.state_names))) from None

    def __getattr__(self, key):
        report = self.__dict__.get("report", {})
        if key in report:
            return report[key]
        raise AttributeError(key)

    def __repr__(self):
        return "<hysim.Run {} ({}): {} samples, {} events, status {}>".format(
            self.report.get("model"), self.report.get("solver"), len(self.t), len(self.report.get("events", [])), self.report.get("status"))


def simulate(model, solver=None, t_end=None, params=None, x0=None, progress=None, progress_interval=0.2, **options):
    """Runs a catalogue model, as ``hysim simulate MODEL`` does, and returns a :class:`Run`.

    ``solver``: ``"event"``, ``"moreau"``, ``"moreau-jean"`` or ``"hybrid"`` (default: the model's own);
    ``params``: {name: value} (see :func:`models`); ``x0``: the initial state in the model's state order;
    ``progress(t, events, steps)`` is called about every ``progress_interval`` seconds of a long run (an
    exception raised there ends the run). Other keywords: the command's options (``h``, ``rtol``, ...).
    A run that fails (a solver failure, say) is returned with its status and message, as the CLI prints
    them; bad arguments raise :class:`ArgumentError`.
    """
    if not isinstance(model, str):
        raise ArgumentError("model: a catalogue name (see hysim.models()), got a {}".format(type(model).__name__))
    if not (isinstance(progress_interval, (int, float)) and progress_interval > 0):
        raise ArgumentError("progress_interval: must be a number > 0, got {!r}".format(progress_interval))
    if progress is not None and not callable(progress):
        raise ArgumentError("progress: must be callable as progress(t, events, steps)")
    raw = _hysim.simulate(model, solver, t_end, dict(params or {}), x0, options, progress, float(progress_interval))
    return Run(raw)


class Observation:
    """One of the paper's observer experiments, as ``hysim observe`` runs it: ``report`` (the JSON it
    prints: gains, bound, settling time, findings, ...) and the arrays of the run: ``t``, ``x``, ``xhat``,
    ``error_norm_sq`` (e'e) and the certified ``bound``; for the beam also ``y``, ``yhat``, ``e_o`` and
    ``error_mode`` ("plant|observer" modes, the four modes of the error dynamics (3))."""

    def __init__(self, raw):
        self.report = _json.loads(raw.pop("json"))
        for key, value in raw.items():
            setattr(self, key, _np.array(value, dtype=object) if key == "error_mode" else value)

    def __getattr__(self, key):
        report = self.__dict__.get("report", {})
        if key in report:
            return report[key]
        raise AttributeError(key)

    def __repr__(self):
        return "<hysim.Observation {}: {} samples>".format(self.report.get("system"), len(self.t))


def observe(system, mode="monolithic", h=None, t_end=None, gains="paper"):
    """The paper's observer experiment for ``"beam"`` (Fig. 3) or ``"rotor"`` (Fig. 6), as ``hysim
    observe`` runs it. ``mode``: ``"monolithic"`` or ``"sampled"``; ``gains``: ``"paper"``, ``"designed"``,
    a gains file's path, or the result of :func:`design` (its certified gains are used)."""
    if isinstance(gains, dict):
        with _tempfile.TemporaryDirectory() as d:
            path = _os.path.join(d, "gains.json")
            with open(path, "w") as f:
                _json.dump(gains, f)
            return Observation(_hysim.observe(system, mode, h, t_end, path))
    return Observation(_hysim.observe(system, mode, h, t_end, str(gains)))


def design(system, objective=None, mu=None, nu=None, kappa=None, gain_bound=None, verify_paper=False, loop_slope="exact"):
    """LMI synthesis (or with ``verify_paper`` verification) of the observer gains of the paper's
    ``"beam"`` or ``"rotor"``, as ``hysim design --json``: a dict with ``feasible``, ``gains``,
    ``certificate`` (P, alpha, the re-checked LMIs' largest eigenvalues), ``bound``, ``solver``, ... An
    infeasible design is returned with ``feasible`` False; bad arguments raise :class:`ArgumentError`."""
    raw = _hysim.design(system, objective, mu, nu, kappa, gain_bound, bool(verify_paper), loop_slope)
    out = _json.loads(raw["json"])
    out["text"] = raw["text"]
    return out


Affine = _hysim.Affine
Affine.__doc__ = """M x + c from numpy matrices (M: k x n, c: k entries, zeros if omitted): a flow, guard,
invariant or reset of a :class:`HybridModel` that runs as compiled code, never entering Python."""


class HybridModel(_hysim.HybridModel):
    """A hybrid automaton written in Python, run by the same event-driven engine (CVODE, guards by
    root-finding) as the catalogue's automata::

        ball = hysim.HybridModel("ball", states=["h", "v"], units=["m", "m/s"])
        ball.add_mode("flight", flow=lambda t, x, u: [x[1], -9.81])
        ball.add_transition("impact", "flight", "flight", guard=lambda t, x, u: [x[0]], direction="falling",
                            reset=lambda t, x, u: [0.0, -0.8 * x[1]])
        run = ball.simulate(x0=[1.0, 0.0], t_end=3, output_interval=0.01)

    Flows, invariants (every component >= 0 while the mode may be active), guards (a transition fires
    when a component crosses zero in ``direction``: rising, falling or either) and resets are Python
    callables ``f(t, x, u)`` returning a sequence (x and u arrive as new numpy arrays) or
    :class:`Affine` maps, which run as compiled code. A callable costs a call into the interpreter
    each time the solver evaluates it: the report's ``python_calls`` counts them (docs/python.md gives
    the cost per call). A callable that raises ends the run with its exception.
    """

    def simulate(self, x0, t_end=None, mode=None, progress=None, progress_interval=0.2, **options):
        """Runs the automaton from ``x0`` to ``t_end`` (default 1) and returns a :class:`Run`; the run
        starts in ``mode``, or without it in the one mode whose invariant admits x0. Options as
        :func:`simulate`'s event-driven ones (rtol, atol, method, output_interval, max_jumps, ...)."""
        if not (isinstance(progress_interval, (int, float)) and progress_interval > 0):
            raise ArgumentError("progress_interval: must be a number > 0, got {!r}".format(progress_interval))
        if progress is not None and not callable(progress):
            raise ArgumentError("progress: must be callable as progress(t, events, steps)")
        return Run(self._simulate(x0, t_end, mode or "", options, progress, float(progress_interval)))

    def simulator(self, x0, t_end=None, mode=None, progress=None, progress_interval=0.2, **options):
        """A persistent run from ``x0``, advanced in pieces up to its horizon ``t_end`` (default 1)::

            sim = ball.simulator(x0=[1, 0], t_end=10)
            sim.advance_to(2.0)            # {"status", "message", "t", "jumps", "steps", "python_calls"} of this call
            sim.t, sim.x, sim.mode, sim.j  # where it stands
            sim.set_state([1, 0])          # change the state (and mode) between calls; the run restarts there
            sim.run()                      # the run so far as a Run

        CVODE keeps its history between calls, so a run cut into pieces costs about what one run costs and
        gives the same arc (plus a sample per piece). Options as :meth:`simulate`'s."""
        if not (isinstance(progress_interval, (int, float)) and progress_interval > 0):
            raise ArgumentError("progress_interval: must be a number > 0, got {!r}".format(progress_interval))
        return Simulator(self, x0, t_end, mode or "", options, progress, float(progress_interval))


class Simulator(_hysim.Simulator):
    """A persistent run of a :class:`HybridModel` (made by :meth:`HybridModel.simulator`)."""

    def run(self):
        """The run so far (samples, events, report) as a :class:`Run`."""
        return Run(self._run())


def _matrix(name, value, vector=False):
    if value is None:
        return None
    a = _np.array(value, dtype=float)
    if vector:
        a = a.reshape(-1)
    elif a.ndim == 1:
        a = a.reshape(1, -1) if name in ("H", "C") else a.reshape(-1, 1)
    if a.ndim != (1 if vector else 2):
        raise ArgumentError("{}: expected a {}, got an array of shape {}".format(name, "vector" if vector else "matrix", a.shape))
    return a


class LureInclusion(_hysim.LureInclusion):
    """A Lur'e differential inclusion x' in A x + B u - G rho(H x + D u), y = C x, from numpy matrices
    and set-valued laws (:mod:`hysim.laws`, one per column of G), run as compiled code::

        block = hysim.LureInclusion("block", A=[[0, 1], [-4, 0]], G=[[0], [1]], H=[[0, 1]],
                                    laws=[hysim.laws.sign(-0.5, 0.5)], states=["x", "v"])
        run = block.simulate(x0=[1, 0], t_end=5, h=1e-3)          # Moreau (default) or solver="event"
        run.phases                                                 # stick/slip phases, as the CLI reports them

    ``u`` is a constant input (B's columns); a 1-D G is a column, a 1-D H or C a row. The dimensions, G's
    rank and the number of laws are checked when it is made (hysim.ModelError names the problem).
    """

    def __init__(self, name, A, G, H, laws, B=None, C=None, D=None, u=None, states=None, units=None):
        super().__init__(name, list(states or []), list(units or []), _matrix("A", A), _matrix("G", G), _matrix("H", H), list(laws),
                         _matrix("B", B), _matrix("C", C), _matrix("D", D), _matrix("u", u, vector=True))

    def simulate(self, x0, t_end=None, solver=None, progress=None, progress_interval=0.2, **options):
        """Runs the inclusion from ``x0`` to ``t_end`` (default 10): ``solver="moreau"`` (default; h,
        theta, law) or ``"event"`` (one law: its stick/slip automaton on CVODE; rtol, atol, ...).
        Returns a :class:`Run`."""
        if not (isinstance(progress_interval, (int, float)) and progress_interval > 0):
            raise ArgumentError("progress_interval: must be a number > 0, got {!r}".format(progress_interval))
        if progress is not None and not callable(progress):
            raise ArgumentError("progress: must be callable as progress(t, events, steps)")
        return Run(self._simulate(x0, t_end, solver, options, progress, float(progress_interval)))


from . import laws  # noqa: E402
from . import plot  # noqa: E402  (matplotlib is imported only when a plot is drawn)
