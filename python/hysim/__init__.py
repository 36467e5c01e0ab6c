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

__all__ = ["ArgumentError", "ModelError", "Run", "Observation", "HybridModel", "Simulator", "Affine", "LureInclusion", "PwlSystem", "Sine", "MechanicalSystem", "LagrangianSystem", "laws", "models", "model",
           "simulate", "observe", "design", "compare", "observed_order", "plot"]


def _check_progress(progress, progress_interval):
    if not (isinstance(progress_interval, (int, float)) and progress_interval > 0):
        raise ArgumentError("progress_interval: must be a number > 0, got {!r}".format(progress_interval))
    if progress is not None and not callable(progress):
        raise ArgumentError("progress: must be callable as progress(t, events, steps)")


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


class _ReportKeys:
    """The report's keys as attributes (run.status, obs.bound_holds, ...)."""

    def __getattr__(self, key):
        report = self.__dict__.get("report", {})
        if key in report:
            return report[key]
        raise AttributeError(key)


class Run(_ReportKeys):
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

    def _pieces(self):
        return {"t": self.t, "j": self.j, "mode_id": self.mode_id, "mode_names": self.mode_names, "x": self.x,
                "state_names": self.state_names, "events": self.report.get("events", [])}

    def __getitem__(self, name):
        try:
            return self.x[:, self.state_names.index(name)]
        except ValueError:
            raise KeyError("no state '{}' (states: {})".format(name, ", ".join(self.state_names))) from None

    def __repr__(self):
        return "<hysim.Run {} ({}): {} samples, {} events, status {}>".format(
            self.report.get("model"), self.report.get("solver"), len(self.t), len(self.report.get("events", [])), self.report.get("status"))


def compare(run, reference, times=None, time_tolerance=0.0, skip_near_events=0.0, event_tolerance=float("inf")):
    """Two runs compared by the library's measures (core/run_comparison.hpp), whichever paradigm made
    them: ``final_state_error`` (max-norm at the end), with ``times`` the ``state_error`` on that grid
    ({max, at, compared, skipped}: each run's state at t, the later sample where t is a jump;
    ``skip_near_events`` leaves out grid times that close to an event of either run), and ``events``:
    each reference event matched to the run's nearest event of the same label within ``event_tolerance``
    ({pairs: [(run index, reference index, gap)], unmatched_run, unmatched_reference, max_gap,
    same_sequence, complete})::

        exact = hysim.simulate("belt-friction", solver="event", rtol=1e-12, atol=1e-14, output_interval=0.01)
        coarse = hysim.simulate("belt-friction", solver="moreau", h=1e-3)
        hysim.compare(coarse, exact, times=np.arange(201) * 0.1, time_tolerance=1e-9)["state_error"]["max"]
    """
    for name, r in (("run", run), ("reference", reference)):
        if not isinstance(r, Run):
            raise ArgumentError("compare: {} must be a hysim.Run, got a {}".format(name, type(r).__name__))
    grid = None if times is None else [float(t) for t in _np.asarray(times, dtype=float).reshape(-1)]
    return _hysim._compare(run._pieces(), reference._pieces(), grid, float(time_tolerance), float(skip_near_events),
                           float(event_tolerance))


def observed_order(h, errors):
    """The order of convergence of a series of runs: ``fitted`` (the least-squares slope of log(error)
    against log(h)) and ``pairwise`` (between neighbouring step sizes)."""
    return _hysim._observed_order([float(v) for v in h], [float(e) for e in errors])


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
    _check_progress(progress, progress_interval)
    raw = _hysim.simulate(model, solver, t_end, dict(params or {}), x0, options, progress, float(progress_interval))
    return Run(raw)


class Observation(_ReportKeys):
    """One of the paper's observer experiments, as ``hysim observe`` runs it: ``report`` (the JSON it
    prints: gains, bound, settling time, findings, ...) and the arrays of the run: ``t``, ``x``, ``xhat``,
    ``error_norm_sq`` (e'e) and the certified ``bound``; for the beam also ``y``, ``yhat``, ``e_o`` and
    ``error_mode`` ("plant|observer" modes, the four modes of the error dynamics (3))."""

    def __init__(self, raw):
        self.report = _json.loads(raw.pop("json"))
        for key, value in raw.items():
            setattr(self, key, _np.array(value, dtype=object) if key == "error_mode" else value)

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


def design(system, objective=None, mu=None, nu=None, kappa=None, gain_bound=None, verify_paper=False, loop_slope="exact",
           modes=None, full=False, physical=False, gain_weight=None):
    """LMI synthesis (or with ``verify_paper`` verification) of the observer gains of the paper's
    ``"beam"`` or ``"rotor"``, as ``hysim design --json``: a dict with ``feasible``, ``gains``,
    ``certificate`` (P, alpha, the re-checked LMIs' largest eigenvalues), ``bound``, ``solver``, ... An
    infeasible design is returned with ``feasible`` False; bad arguments raise :class:`ArgumentError`.
    ``"fe-beam"``: the finite-element beam's common gain by the circle criterion, no SDP (``modes``,
    default 24, or ``full`` for all 112, with ``physical`` in the physical coordinates; ``gain_weight``), as
    ``hysim design fe-beam --json``."""
    raw = _hysim.design(system, objective, mu, nu, kappa, gain_bound, bool(verify_paper), loop_slope, modes, bool(full),
                        bool(physical), gain_weight)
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

    def simulate(self, x0, t_end=None, mode=None, u=None, progress=None, progress_interval=0.2, **options):
        """Runs the automaton from ``x0`` to ``t_end`` (default 1) and returns a :class:`Run`; the run
        starts in ``mode``, or without it in the one mode whose invariant admits x0. ``u``: the input of a
        model with ``input_dim`` > 0 (a constant, a :class:`Sine` or a Python function u(t)). Options as
        :func:`simulate`'s event-driven ones (rtol, atol, method, output_interval, max_jumps, ...)."""
        _check_progress(progress, progress_interval)
        return Run(self._simulate(x0, t_end, mode or "", u, options, progress, float(progress_interval)))

    def simulator(self, x0, t_end=None, mode=None, u=None, progress=None, progress_interval=0.2, **options):
        """A persistent run from ``x0``, advanced in pieces up to its horizon ``t_end`` (default 1)::

            sim = ball.simulator(x0=[1, 0], t_end=10)
            sim.advance_to(2.0)            # {"status", "message", "t", "jumps", "steps", "python_calls"} of this call
            sim.t, sim.x, sim.mode, sim.j  # where it stands
            sim.set_state([1, 0])          # change the state (and mode) between calls; the run restarts there
            sim.run()                      # the run so far as a Run

        CVODE keeps its history between calls, so a run cut into pieces costs about what one run costs and
        gives the same arc (plus a sample per piece). Options as :meth:`simulate`'s."""
        _check_progress(progress, progress_interval)
        return Simulator(self, x0, t_end, mode or "", u, options, progress, float(progress_interval))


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
        _check_progress(progress, progress_interval)
        return Run(self._simulate(x0, t_end, solver, options, progress, float(progress_interval)))

    def stream(self, x0, t_end=10.0, h=1e-3, theta=1.0, every=1, on_step=None, on_phase_change=None, samples_csv=None,
               events_csv=None):
        """A Moreau run into recording sinks instead of arrays, for runs too long to keep: ``on_step(t, x)``
        every ``every``-th step (and at the end), ``on_phase_change(t, component, from_region, to_region, x)``
        at each phase change, and/or CSV files streamed while the run goes (``samples_csv``: t, j, mode, the
        state every ``every``-th step; ``events_csv``: t, j, label, the state), in constant memory. Returns
        the summary (status, message, t_final, steps, jumps, stick_steps, wall_time_s, final_state). An
        exception raised in a callback ends the run."""
        return self._stream(_np.array(x0, dtype=float), float(t_end), float(h), float(theta), int(every), on_step,
                            on_phase_change, samples_csv or "", events_csv or "")

    def design_observer(self, objective=None, nu=None, kappa=None, gain_bound=None):
        """The Lur'e observer (10), x̂' = A x̂ + B u + L (y - C x̂) - G ρ(H x̂ + K (y - C x̂)), with L and K
        from the passivity LMI (14) (CSDP), loop-transformed where a law is not monotone (``loop_slope``:
        the m used), the certificate re-checked: the dict ``hysim design rotor --json`` prints, less the
        rotor's own keys. ``objective``: "decay" (default), "nu", "gain" or "feasible" (for a given ``nu``)."""
        return _json.loads(self._design(objective, nu, kappa, gain_bound))

    def observe(self, gains, x0, xhat0, t_end=10.0, integration="monolithic", h=1e-3):
        """Plant and observer run together with the inclusion's constant input: "monolithic" (Moreau on
        both, step ``h``) or "sampled" (plant event-driven, observer stepped every ``h``). ``gains``: a
        certified design (its bound is then checked at every sample) or a dict {"L": ..., "K": ...}.
        Returns an :class:`Observation` (t, x, xhat, error_norm_sq, bound; report: bound_holds, ...)."""
        bound = None
        if "feasible" in gains:
            if not gains["feasible"]:
                raise ArgumentError("gains: the design is not certified ({}); its gains are not used".format(gains.get("message", "")))
            bound = (float(gains["bound"]["prefactor"]), float(gains["bound"]["rate"]))
            gains = gains["gains"]
        L = _np.array(gains["L"], dtype=float)
        K = _np.array(gains["K"], dtype=float)
        L = L.reshape(-1, 1) if L.ndim == 1 else L
        K = K.reshape(-1, 1) if K.ndim == 1 else K
        return Observation(self._observe(L, K, _np.array(x0, dtype=float), _np.array(xhat0, dtype=float), float(t_end), integration,
                                         float(h), bound))


Sine = _hysim.Sine
Sine.__doc__ = """u(t) = amplitude sin(2 pi frequency_hz t + phase): a plant's input, compiled (no call into Python)."""


def _gain_matrices(gains, n):
    """Gains as n x p matrices: a list of arrays (a flat one is a column), or a design's result."""
    if isinstance(gains, dict):
        if not gains.get("feasible"):
            raise ArgumentError("gains: the design is not certified ({}); its gains are not used".format(gains.get("message", "")))
        gains = [gains["gains"]["L{}".format(k + 1)] for k in range(len(gains["gains"]))]
    out = []
    for g in gains:
        a = _np.array(g, dtype=float)
        out.append(a.reshape(n, -1) if a.ndim == 1 else a)
    return out


class PwlSystem(_hysim.PwlSystem):
    """A continuous piecewise-linear plant x' = A_j x + B u in region j, y = C x (the paper's system (1)
    with any number of modes), and its switched observer (2)::

        plant = hysim.PwlSystem(A=[A1, A2], B=B, C=C, H=H)         # two modes split by H'x = 0
        d = plant.design_observer()                                # LMIs (4a)-(4b) by CSDP, re-checked
        obs = plant.observe(d, x0=x0, xhat0=xhat0, t_end=10, u=hysim.Sine([1.0], 0.5))
        obs.bound_holds, obs.error_mode                            # e'e under the certified bound, the 4 error modes

    Two modes take ``H`` (mode 1 where H'x <= 0); more take ``boundaries``: (mode_a, mode_b, H) with mode_a on
    H'x <= 0. The vector field must be continuous across each boundary (A_a - A_b = d H'): checked when
    made, as are the dimensions (hysim.ModelError names the problem)."""

    def __init__(self, A, C, B=None, H=None, boundaries=None, mode_names=None):
        As = [_matrix("A", a) for a in A]
        bs = [(int(a), int(b), _np.array(h, dtype=float).reshape(-1)) for a, b, h in (boundaries or [])]
        super().__init__(As, _matrix("B", B), _matrix("C", C), _matrix("H", H, vector=True), bs, list(mode_names or []))

    def design_observer(self, objective=None, mu=None, kappa=None, gain_bound=None):
        """The observer gains by the LMIs (4a)-(4b) (CSDP), as ``hysim design --json`` reports a design: a dict
        with ``feasible``, ``gains`` (L1, L2, ...), ``certificate`` (P, mu, alpha, each LMI's largest
        eigenvalue re-checked from the plant's matrices), ``bound``, ``solver``. ``objective``: "decay"
        (default: maximise alpha), "mu", "gain" or "feasible" (for a given ``mu``)."""
        return _json.loads(self._design(objective, mu, kappa, gain_bound))

    def design_observer_circle(self, gain_weight=None, gain=None, target_alpha=None):
        """One gain for both modes of a bimodal plant, certified without an SDP (the circle criterion:
        Hamiltonian eigenvalue tests and Riccati equations, O(n^3); hysim design fe-beam). Without
        ``gain``, L is synthesised (``gain_weight``: gamma of P L = (gamma/2) C', default 200); with
        ``gain`` (n x p), its exact decay rate is certified; ``target_alpha`` [1/s] synthesises for that rate
        instead of the fastest (smaller gains). A dict as ``hysim design fe-beam --json``:
        ``feasible``, ``gains`` (L1 = L2), ``certificate`` (re-checked), ``alpha_bracket``, ``basis``
        ("eigen-basis ..." when the certificate is of the plant in z = V^-1 x), ``times_s`` and
        ``certificate_matrices`` (what --certificate-out writes)."""
        if gain is not None:
            gain = _np.asarray(gain, dtype=float)
            gain = gain[:, None] if gain.ndim == 1 else gain  # a flat gain is the one output's column
        return _json.loads(self._design_circle(gain_weight, gain, target_alpha))

    def verify_gains(self, gains, kappa=None):
        """Do these gains (one n x p matrix per mode) satisfy (4a)-(4b)? The largest mu they certify, as a
        design's dict (``feasible`` False if none > 0)."""
        return _json.loads(self._verify(_gain_matrices(gains, self.state_dim), kappa))

    def observe(self, gains, x0, xhat0, t_end=1.0, u=None, integration="monolithic", h=1e-3, validation_output=None):
        """Plant and observer run together from x0 and xhat0: ``integration`` "monolithic" (one coupled
        automaton, event-driven; ``h`` the output interval) or "sampled" (the observer stepped every ``h``).
        ``gains``: one matrix per mode, or a certified design (its bound is then checked at every sample).
        ``u``: None, a constant, a :class:`Sine` or a Python function u(t). ``validation_output`` (1 x n, default
        C's first row) is the output y, yhat and e_o = yhat - y report (the beam's C2). Returns an :class:`Observation`
        (t, x, xhat, y, yhat, e_o, error_norm_sq, bound, error_mode; report: bound_holds, settling_time_s, ...)."""
        bound = None
        if isinstance(gains, dict) and gains.get("feasible"):
            bound = (float(gains["bound"]["prefactor"]), float(gains["bound"]["rate"]))
        L = _gain_matrices(gains, self.state_dim)
        v = None if validation_output is None else _matrix("validation_output", validation_output)
        return Observation(self._observe(L, _np.array(x0, dtype=float), _np.array(xhat0, dtype=float), float(t_end), u,
                                         integration, float(h), v, bound))


class MechanicalSystem(_hysim.MechanicalSystem):
    """A mechanical system with unilateral contacts, M q'' + C q' + K q = f0 + W P, gaps g = W' q + g0 >= 0,
    Newton's restitution per contact (and Coulomb friction where ``friction`` is given, with tangential
    directions ``Wt``), from numpy matrices, run as the catalogue's mechanical models are::

        ball = hysim.MechanicalSystem("ball", M=[[1]], f0=[-9.81], W=[[1]], g0=[0], restitution=[0.8],
                                      coordinates=["h"], contact_names=["floor"])
        ball.simulate(x0=[1, 0], t_end=5)                      # event-driven impacts, Zeno completed
        ball.simulate(x0=[1, 0], solver="moreau-jean", h=1e-3)  # or "hybrid"

    The state is [q; q'] (names: the coordinates and "<name>_dot"). The data are checked when made (M
    symmetric positive definite, C and K positive semidefinite, no zero gradient, e in [0, 1]: hysim.ModelError).
    With friction only Moreau-Jean runs it (the default then)."""

    def __init__(self, name, M, W, g0, restitution, C=None, K=None, f0=None, friction=None, Wt=None, contact_names=None,
                 coordinates=None):
        super().__init__(name, _matrix("M", M), _matrix("W", W), _matrix("g0", g0, vector=True), _matrix("restitution", restitution, vector=True),
                         _matrix("C", C), _matrix("K", K), _matrix("f0", f0, vector=True), _matrix("friction", friction, vector=True),
                         _matrix("Wt", Wt), list(contact_names or []), list(coordinates or []))

    def simulate(self, x0, t_end=None, solver=None, progress=None, progress_interval=0.2, **options):
        """Runs from ``x0`` = [q0; v0] to ``t_end`` (default 10): ``solver`` "event" (default without
        friction), "moreau-jean" or "hybrid"; options as :func:`simulate`'s. Returns a :class:`Run`."""
        _check_progress(progress, progress_interval)
        return Run(self._simulate(x0, t_end, solver, options, progress, float(progress_interval)))


class LagrangianSystem(_hysim.LagrangianSystem):
    """A nonlinear mechanical system with contacts, M(q) q'' = f(t, q, v) + W(q) P, gaps g(q) >= 0 with W = dg/dq',
    written as Python functions and run by Moreau-Jean time-stepping (the forces explicit at the step's
    midpoint, the contacts implicit)::

        pendulum = hysim.LagrangianSystem("pendulum", dofs=1, contacts=1,
                                          mass=lambda q: [[1.0]], force=lambda t, q, v: [-9.81 * np.sin(q[0])],
                                          gaps=lambda q: [np.sin(0.3) - np.sin(q[0])], gradients=lambda q: [[-np.cos(q[0])]],
                                          restitution=[0.7], coordinates=["theta"], contact_names=["wall"])
        pendulum.simulate(x0=[-0.8, 0.0], t_end=5, h=1e-3)

    ``mass`` and ``gradients`` (and ``tangents``, the tangential directions where ``friction`` is given) return
    matrices (n x n, n x c), ``force`` and ``gaps`` sequences. Each is called at the run's start and checked
    (sizes, M symmetric positive definite), then once or more per step: the report's wall time shows what the
    interpreter costs."""

    def __init__(self, name, dofs, contacts, mass, gaps, gradients, restitution, force=None, friction=None, tangents=None,
                 contact_names=None, coordinates=None):
        super().__init__(name, int(dofs), int(contacts), mass, force, gaps, gradients, _matrix("restitution", restitution, vector=True),
                         _matrix("friction", friction, vector=True), tangents, list(contact_names or []), list(coordinates or []))

    def simulate(self, x0, t_end=None, progress=None, progress_interval=0.2, **options):
        """Runs from ``x0`` = [q0; v0] to ``t_end`` (default 10) by Moreau-Jean (h, theta, gamma). Returns a :class:`Run`."""
        _check_progress(progress, progress_interval)
        return Run(self._simulate(x0, t_end, options, progress, float(progress_interval)))


from . import laws  # noqa: E402
from . import plot  # noqa: E402  (matplotlib is imported only when a plot is drawn)
