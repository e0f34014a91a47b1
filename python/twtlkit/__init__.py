"""twtlkit: TWTL specifications, certified lower bounds on interval models, certified multi-robot
task allocation — the C++ toolkit of the same name, as Python values.

Put ``build/python`` on ``PYTHONPATH`` and ``import twtlkit``. Every function calls the C++ module
libraries (the extension ``twtlkit._twtlkit``); this file only reads files, converts Python and
NumPy data to the documented JSON formats (so the same readers validate them) and back.

Exact numbers are :class:`fractions.Fraction`; floats beside them are the C++ doubles. Bad input
raises :class:`twtlkit.SpecError` (a ``ValueError``) with ``.file``, ``.line``, ``.column`` and
``.message``. Long calls release the GIL, so they can run in threads.
"""

import json as _json
import os as _os
from fractions import Fraction

from . import _twtlkit
from ._twtlkit import (  # noqa: F401  (re-exported)
    Dfa,
    Formula,
    IntervalModel,
    Scenario,
    SpecError,
    dfa,
    monitor,
    parse,
    read_model,
    read_scenario,
    robust_reachability,
    static_bounds as _static_bounds,
)

__all__ = [
    "Dfa", "Formula", "Fraction", "IntervalModel", "Scenario", "SpecError", "allocate", "audit",
    "dfa", "load_model", "load_scenario", "model_from_arrays", "model_from_data", "monitor", "parse",
    "parse_spec_file", "read_model", "read_scenario", "robust_reachability", "static_bounds",
]


def _read(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8")


def parse_spec_file(path):
    """The formulas of a ``.twtl`` file (one per line, ``#`` comments), as :class:`Formula` values
    (``.line`` is the line in the file). Any bad line raises :class:`SpecError`."""
    return _twtlkit.parse_spec_file(_read(path), str(path))


# ---- DFAs: the transitions exactly as the JSON schema groups them (the C++ writer is the one home)
def _dfa_transitions(self):
    """``[{'from', 'to', 'letters'}]`` as in :meth:`to_json` (letters are bitmasks)."""
    return _json.loads(self.to_json())["transitions"]


Dfa.transitions = property(_dfa_transitions)
Dfa.states = property(lambda self: list(range(self.num_states)), doc="the states 0 … num_states − 1")


# ---- scenarios and interval models
def load_scenario(path):
    """Reads and validates a YAML scenario file (errors raise :class:`SpecError`, located)."""
    return read_scenario(_read(path), str(path))


def load_model(path, goal_label="goal"):
    """Reads an interval model: a twtlkit JSON model, or a Storm DRN file (``*.drn``; the goal is
    the states labelled ``goal_label``). Probabilities are read exactly."""
    path = str(path)
    return read_model(_read(path), path, drn=path.endswith(".drn"), goal_label=goal_label)


def _number_text(x):
    """A probability as the model reader reads it: Fractions and strings exactly, ints as they
    are, floats as their shortest round-trip decimal (``0.1`` is read as 1/10)."""
    if isinstance(x, bool):
        raise TypeError("a probability cannot be a bool")
    if isinstance(x, Fraction):
        return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"
    if isinstance(x, str):
        return x
    if isinstance(x, int):
        return str(x)
    return repr(float(x))


def model_from_data(model_type, states, initial, goal, transitions, name="<python>"):
    """An interval model from Python data, validated by the JSON model reader.

    ``model_type``: ``"idtmc"`` or ``"imdp"``; ``transitions``: tuples ``(from, to, lower, upper)``
    (idtmc) or ``(from, action, to, lower, upper)`` (imdp), or dicts with those keys; probabilities
    as :class:`Fraction`, ``"p/q"`` or decimal strings, ints, or floats (read as their shortest
    decimal, ``repr``). Rows are validated (lo ≤ hi, Σlo ≤ 1 ≤ Σhi), never renormalized; a bad row
    raises :class:`SpecError` naming its state and action.
    """
    rows = []
    for t in transitions:
        if isinstance(t, dict):
            d = dict(t)
        elif model_type == "imdp":
            frm, action, to, lo, hi = t
            d = {"from": frm, "action": action, "to": to, "lower": lo, "upper": hi}
        else:
            frm, to, lo, hi = t
            d = {"from": frm, "to": to, "lower": lo, "upper": hi}
        d["lower"] = _number_text(d["lower"])
        d["upper"] = _number_text(d["upper"])
        d["from"], d["to"] = str(d["from"]), str(d["to"])
        rows.append(d)
    doc = {"model_type": model_type, "states": [str(s) for s in states], "initial": str(initial),
           "goal": [str(g) for g in goal], "transitions": rows}
    return read_model(_json.dumps(doc, indent=0), name)


def model_from_arrays(lower, upper, goal, initial=0, states=None, actions=None, name="<numpy>"):
    """An interval model from NumPy (or nested-list) arrays.

    ``lower``/``upper`` of shape (S, S) give an interval DTMC (row = from, column = to), of shape
    (S, A, S) an interval MDP with A actions per state (a choice whose row is all zero is absent).
    An entry with ``upper == 0`` is no transition. ``goal``: indices or a boolean mask of length S;
    ``initial``: an index. Floats are read as their shortest decimal (see :func:`model_from_data`).
    """
    import numpy as np

    lo = np.asarray(lower, dtype=float)
    hi = np.asarray(upper, dtype=float)
    if lo.shape != hi.shape or lo.ndim not in (2, 3) or lo.shape[0] != lo.shape[-1]:
        raise ValueError("lower and upper must both have shape (S, S) or (S, A, S)")
    n = lo.shape[0]
    names = [str(s) for s in states] if states is not None else [f"s{i}" for i in range(n)]
    if len(names) != n:
        raise ValueError(f"{len(names)} state names for {n} states")
    goal = np.asarray(goal)
    goal_idx = np.flatnonzero(goal) if goal.dtype == bool else goal.astype(int).ravel()
    rows = []
    if lo.ndim == 2:
        for i, j in zip(*np.nonzero(hi)):
            rows.append((names[i], names[j], float(lo[i, j]), float(hi[i, j])))
        kind = "idtmc"
    else:
        acts = [str(a) for a in actions] if actions is not None else [f"a{k}" for k in range(lo.shape[1])]
        for i, k, j in zip(*np.nonzero(hi)):
            rows.append((names[i], acts[k], names[j], float(lo[i, k, j]), float(hi[i, k, j])))
        kind = "imdp"
    return model_from_data(kind, names, names[int(initial)], [names[g] for g in goal_idx], rows, name)


def static_bounds(scenario, robots=None, tasks=None, start=None, policy=None, pi_eps_on="normal",
                  certificate=False, progress=None, numpy=False):
    """Static lower bounds (paper §4.2 A) per robot × task × start cell, as ``twtlkit bound``.

    ``scenario``: a :class:`Scenario` or a file path. ``start``: None (each robot's start cell), a
    cell ``(row, col)``, or ``"all"`` (every cell the robot may occupy). The result's
    ``"guarantee"`` states what the numbers mean: sound lower bounds, never above the exact robust
    minimum (``certificate=True`` adds a bound certificate that :func:`audit` re-checks exactly).

    With ``numpy=True`` the result also has ``"pi_eps_array"`` / ``"robust_optimal_array"``:
    shape (robots, tasks) for one start cell per robot, or (robots, tasks, rows, cols) for
    ``start="all"`` (NaN where the robot may not be), in the order of ``"robots"`` and ``"tasks"``.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    out = _static_bounds(scenario, robots=robots, tasks=tasks, start=start, policy=policy,
                         pi_eps_on=pi_eps_on, certificate=certificate, progress=progress)
    if numpy:
        import numpy as np

        ri = {r: i for i, r in enumerate(out["robots"])}
        ti = {t: k for k, t in enumerate(out["tasks"])}
        grid = out["start"] == "all"
        for key in ("pi_eps", "robust_optimal"):
            if out["bounds"] and out["bounds"][0][key] is None:
                continue
            shape = (len(ri), len(ti)) + ((out["rows"], out["cols"]) if grid else ())
            a = np.full(shape, np.nan)
            for b in out["bounds"]:
                i, k = ri[b["robot"]], ti[b["task"]]
                for cell, v in zip(b["cells"], b[key]):
                    a[(i, k) + (tuple(cell) if grid else ())] = v
            out[key + "_array"] = a
    return out


# ---- allocation and audits
def _instance_text(instance):
    if isinstance(instance, dict):
        def exact(x):
            return _number_text(x) if isinstance(x, Fraction) else x
        doc = _json.loads(_json.dumps(instance, default=exact))
        return _json.dumps(doc), "<instance>"
    path = str(instance)
    return _read(path), path


def allocate(instance, mode="stochastic", solver="interior-point", gap=1e-6, time_limit=60.0,
             certificate=False):
    """Allocates the tasks of an instance (a dict in the instance JSON format, or a file path) to
    the robots: problem (3)/(4) of the paper in ``mode`` ``"stochastic"`` (the paper's, a
    multistart local method), ``"deterministic"`` (0–1, Cbc, proven optimal) or ``"global"``
    (spatial branch and bound, with a gap). Every reported allocation is certified exactly
    (``"exactly_verified"``); ``"allocation_exact"`` gives its entries as Fractions (they are
    dyadic, so the floats are exact too). ``certificate=True`` adds the allocation certificate's
    text (an instance from a file is recorded by path and SHA-256). Releases the GIL.
    """
    text, name = _instance_text(instance)
    out = _twtlkit.allocate_text(text, name, mode=mode, solver=solver, gap=gap,
                                 time_limit=time_limit, certificate=certificate)
    out["allocation_exact"] = [[Fraction(x) for x in row] for row in out["allocation"]]
    return out


def audit(certificate, sources=(), expect_thresholds=None, base_dir=None):
    """Re-checks a bound or allocation certificate (a file path, or its JSON text) exactly, as
    ``twtlkit audit``: ``"verdict"`` is ``"VALID"``, ``"VALID-UNBOUND"`` (inputs listed in
    ``"unbound"`` taken on trust) or ``"INVALID"`` (``"findings"`` say why). ``sources``: files the
    certificate names (moved sources); ``expect_thresholds``: ``{task: exact text or Fraction}``;
    ``base_dir``: where relative sources are looked up (default: the certificate's folder, or the
    working directory for a text)."""
    text = str(certificate)
    file = "<certificate>"
    if not text.lstrip().startswith("{"):
        file = text
        text = _read(file)
    expected = {k: _number_text(v) for k, v in (expect_thresholds or {}).items()}
    return _twtlkit.audit_text(text, file, sources=[str(s) for s in sources],
                               expect_thresholds=expected, base_dir=base_dir)
