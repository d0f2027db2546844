"""hoptune from Python: simulate Kenken, load a study's results, analyse a gait's stability.

The functions call the same C++ library as the ``hoptune`` program
(docs/python.md): ``simulate`` runs what ``hoptune simulate`` runs and
returns the same summary, ``stability`` is ``hoptune poincare`` (with a
results folder: ``hoptune poincare --study DIR``), and ``load_study`` reads a
results folder written by ``hoptune study``. All values are SI
(docs/conventions.md). An input the library refuses raises ValueError with
its message (file, key, value, valid range).

Relative paths are read from the working directory, or else from the source
tree the module was built from (as the ``hoptune`` program does), so the
committed studies and results work from anywhere.
"""

import csv
import json
import math
import numbers
import os
import warnings

import numpy as np

from . import _hoptune

__version__ = _hoptune.__version__
__all__ = ["simulate", "load_study", "stability", "read_params"]


def _params_args(params):
    """(file, dict) for the C++ side from a path, a dict or None."""
    if params is None:
        return None, None
    if isinstance(params, (str, os.PathLike)):
        return os.fspath(params), None
    if isinstance(params, dict):
        values = {}
        for key, value in params.items():
            if not isinstance(key, str):
                raise ValueError(f"params (dict): key {key!r} is not a string")
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"params (dict): key '{key}' = {value!r} is not a number")
            values[key] = float(value)
        return None, values
    raise TypeError(f"params must be a file path or a dict, not {type(params).__name__}")


def _number(name, value):
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: {value!r} is not a number")
    return float(value)


def _path(value):
    return None if value is None else os.fspath(value)


def read_params(path):
    """The FSM parameter set of a file (studies/*.yaml, best_params.yaml) as a dict."""
    return _hoptune.read_params(os.fspath(path))


def simulate(duration=None, params=None, speed=None, model=None, scenario=None, initial=None,
             drop_height=None, leg_length=None, initial_speed=None, accuracy=None, out=None):
    """One run of Kenken, as ``hoptune simulate`` with the same options.

    duration: simulated time [s] (default: that of ``hoptune simulate``).
    params: the FSM controller's parameters, a file path or a dict of every
        key (``read_params`` / ``load_study(...)["best_params"]``). With
        params or speed the FSM controller runs (the CLI's ``--params`` /
        ``--speed``); without either, the valves stay closed (zero input)
        unless a scenario sets the input.
    speed: desired forward speed, overrides xdot_d [m/s].
    model: model file (default studies/models/kenken.yaml).
    scenario: a scenario file (studies/characteristic/...); it sets the
        model, duration, initial condition, accuracy and open-loop input.
    initial: "drop", "standing" or a state file (e.g. a fixed point written
        by ``hoptune poincare``, whose controller memory is restored).
    drop_height, leg_length, initial_speed: the initial condition [m, m, m/s].
    accuracy: integrator accuracy (default: the model file's).
    out: also write timeseries.csv and summary.json into this folder.

    Returns a dict: one numpy array per column of timeseries.csv (same names
    and order, "t" first), and "summary", the dict summary.json holds
    ("command" records this call).
    """
    params_file, params_dict = _params_args(params)
    args = {k: v for k, v in [("duration", duration), ("params", params), ("speed", speed),
                              ("model", model), ("scenario", scenario), ("initial", initial),
                              ("drop_height", drop_height), ("leg_length", leg_length),
                              ("initial_speed", initial_speed), ("accuracy", accuracy),
                              ("out", out)] if v is not None}
    command = ["hoptune.simulate"] + [
        f"{k}=<dict>" if isinstance(v, dict) else f"{k}={os.fspath(v) if isinstance(v, os.PathLike) else v}"
        for k, v in args.items()]
    columns, summary, notes = _hoptune.simulate(
        duration=_number("duration", duration), model=_path(model), scenario=_path(scenario),
        params_file=params_file, params_dict=params_dict, speed=_number("speed", speed),
        initial=_path(initial), drop_height=_number("drop_height", drop_height),
        leg_length=_number("leg_length", leg_length),
        initial_speed=_number("initial_speed", initial_speed),
        accuracy=_number("accuracy", accuracy), out=_path(out), command=command)
    for note in notes:
        warnings.warn(note)
    result = dict(columns)
    result["summary"] = json.loads(summary)
    return result


def _history(path):
    """history.csv as {column: array}: numbers as float arrays (an empty cell
    is NaN), text columns (the failure reason) as lists of str."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    history = {}
    for i, name in enumerate(header):
        cells = [row[i] if i < len(row) else "" for row in body]
        try:
            history[name] = np.array([float(c) if c != "" else math.nan for c in cells])
        except ValueError:
            history[name] = cells
    return history


def _json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load_study(dir):
    """A study's results folder (``hoptune study``), or one speed folder of a gait library.

    Returns a dict:
      "best_params": the best set (best_params.yaml) as a dict,
      "summary": summary.json,
      "study": the resolved study (its study.yaml, every default filled in),
      "study_file": where that was read,
      "history": history.csv as {column: numpy array} (None if absent),
      "stability": stability/stability.json, or None if there is no report.
    """
    dir = _hoptune.resolve_data_path(os.fspath(dir))
    settings, study_file = _hoptune.study_settings(dir)
    best = _hoptune.best_params_file(dir)

    def optional(name, read):
        path = os.path.join(dir, name)
        return read(path) if os.path.exists(path) else None

    return {
        "best_params": _hoptune.read_params(best),
        "summary": optional("summary.json", _json),
        "study": settings,
        "study_file": study_file,
        "history": optional("history.csv", _history),
        "stability": optional(os.path.join("stability", "stability.json"), _json),
    }


def stability(target, speed=None, model=None, study=None, full=True, threads=None, out=None):
    """Limit cycle and Floquet multipliers of a gait on the flight-apex section (``hoptune poincare``).

    target: a results folder (its best set, model and the stability settings
        of its study, as ``hoptune poincare --study DIR``), or a parameter set
        (a file path or a dict of every key).
    speed: desired speed [m/s] (default: the set's xdot_d).
    model: model file (default: the study's, or studies/models/kenken.yaml).
    study: with a parameter set, a study file whose stability section sets
        the analysis (default: the analysis defaults of ``hoptune poincare``).
    full: also the step-size study and decay check of a Newton analysis.
    threads: OpenMP threads (default: OMP_NUM_THREADS or every core); the
        result does not depend on it.
    out: also write the report (stability.json, stability.md, plots) there.

    Returns a dict: "ok", "failure", "method", "speed", "multipliers"
    (complex numpy array, largest modulus first), "spectral_radius",
    "verdict" ("stable", "marginal", "unstable", or None without a cycle),
    "has_cycle", "no_cycle_reason", "states", "fixed_point" (numpy array in
    the order of "states"; the regression's centre), "period", "residual",
    "radius_interval" (the regression's bootstrap interval, else None) and
    "report" (what stability.json holds).
    """
    study_dir = None
    params_file = params_dict = None
    if isinstance(target, (str, os.PathLike)) and os.path.isdir(
            _hoptune.resolve_data_path(os.fspath(target))):
        study_dir = os.fspath(target)
    else:
        params_file, params_dict = _params_args(target)
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, numbers.Integral)):
        raise ValueError(f"threads: {threads!r} is not a whole number")
    result, report = _hoptune.stability(
        study_dir=study_dir, params_file=params_file, params_dict=params_dict,
        speed=_number("speed", speed), model=_path(model), study_file=_path(study),
        full=bool(full), threads=threads, out=_path(out))
    result["report"] = json.loads(report)
    return result
