"""lacs: model-free adaptive control of underactuated robots with delays, from Python.

The numerics are the Rust crates of the ``lacs`` toolkit (the same code the ``lacs`` command-line
tool runs); every call below releases the GIL while Rust computes, and no Python runs inside a
simulation. Results come back as NumPy arrays and plain dicts with the same field names as the
CLI's ``--json`` output and ``trajectory.csv`` columns.

Quick start::

    import lacs
    sc = lacs.Scenario.preset("ship-sine").with_({"simulation.horizon_s": 5})
    r = lacs.run(sc)
    print(r.status, r.metrics["rmsd_pct"], r.t[-1], r["y1"][-1])
    cd = lacs.critical_delay(lacs.Scenario.preset("ch4-3d"), max_delay=0.2, bound=100)
    print(cd["critical_delay_s"])
    table = lacs.sweep(sc, {"controller.gamma": [1e4, 1e5]}, "rmsd")
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lacs
from ._lacs import AnalysisError, ScenarioError

__all__ = [
    "AnalysisError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SweepResult",
    "critical_delay",
    "lti_margin",
    "presets",
    "run",
    "sweep",
    "thread_count",
]

__version__ = "0.1.0"

#: Step budget of each critical-delay run unless told otherwise (as the CLI's ``--max-steps``).
SEARCH_MAX_STEPS: int = _lacs.SEARCH_MAX_STEPS


def presets() -> List[Tuple[str, str]]:
    """The built-in scenarios as ``[(name, description), ...]`` (as ``lacs scenarios`` lists them)."""
    return list(_lacs.presets())


def thread_count() -> int:
    """Worker threads of the Rust thread pool (``RAYON_NUM_THREADS`` sets it before import)."""
    return _lacs.thread_count()


def _dotted(key: str) -> str:
    """``controller__gamma`` → ``controller.gamma`` (keyword-argument spelling of a dotted key)."""
    return key.replace("__", ".")


class Scenario:
    """A validated scenario: a preset or TOML file plus the overrides applied to it.

    Scenarios are immutable values: :meth:`with_` returns a new, re-validated scenario. Every
    key of the scenario file can be read with ``sc["controller.gamma"]`` and changed with
    ``sc.with_({"controller.gamma": 1e5})`` or ``sc.with_(controller__gamma=1e5)`` (a double
    underscore stands for the dot), including the plant's parameter tables
    (``plant.arm.m_e``, ``plant.ship.sea_roll``, ``plant.parameters.m_p`` for plants from
    equations). A bad file or value raises :class:`ScenarioError` with ``file``, ``line``,
    ``column``, ``key`` and ``message``.

    Scenarios pickle (as their source text and overrides), so they can be sent to other
    processes.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_lacs.Scenario") -> None:
        """Wraps a native scenario; use :meth:`preset` or :meth:`from_toml` instead."""
        if not isinstance(native, _lacs.Scenario):
            raise TypeError("use Scenario.preset(name) or Scenario.from_toml(path_or_text)")
        self._native = native

    @classmethod
    def preset(cls, name: str) -> "Scenario":
        """The built-in scenario ``name`` (see :func:`presets`)."""
        return cls(_lacs.Scenario.preset(name))

    @classmethod
    def from_toml(cls, path_or_text: Union[str, "os.PathLike[str]"], name: Optional[str] = None) -> "Scenario":
        """A scenario from a TOML file (a path) or from TOML text.

        A string holding a newline or ``=`` that is not an existing file is read as TOML text;
        ``name`` is then the source name shown in errors (default ``<string>``).
        """
        return cls(_lacs.Scenario.from_toml(os.fspath(path_or_text), name))

    def with_(self, overrides: Optional[Mapping[str, Any]] = None, /, **kw: Any) -> "Scenario":
        """A copy with overrides applied after this scenario's own, validated at once.

        ``overrides`` maps dotted keys to values; keyword arguments spell the dots as ``__``
        (``controller__gamma=1e5``). Values are numbers, bools, strings (TOML value text or a
        bare word such as ``"model-reference"``) or lists / NumPy arrays of numbers.
        """
        merged: Dict[str, Any] = dict(overrides or {})
        merged.update({_dotted(k): v for k, v in kw.items()})
        return Scenario(self._native.with_overrides(merged))

    def to_toml(self) -> str:
        """The effective TOML text: the source text with the overrides applied."""
        return self._native.to_toml()

    def __getitem__(self, key: str) -> Any:
        """The value at the dotted ``key``; plant parameters left at their defaults included."""
        return self._native.get(key)

    def get(self, key: str, default: Any = None) -> Any:
        """``self[key]``, or ``default`` when the scenario has no such key."""
        try:
            return self._native.get(key)
        except KeyError:
            return default

    def plant_parameters(self) -> Dict[str, Tuple[Any, str, str]]:
        """Every plant parameter in effect: ``{"plant.<key>": (value, unit, meaning)}``."""
        return dict(self._native.plant_parameters())

    @property
    def name(self) -> str:
        """The scenario's ``name``."""
        return self._native.name

    @property
    def description(self) -> str:
        """The scenario's ``description``."""
        return self._native.description

    @property
    def source_name(self) -> str:
        """``preset:<name>``, the file path, or the name given for TOML text."""
        return self._native.source_name

    @property
    def source_text(self) -> str:
        """The TOML text before overrides."""
        return self._native.source_text

    @property
    def overrides(self) -> List[str]:
        """The overrides applied, as ``key.path=value`` strings (what ``lacs ... --set`` takes)."""
        return list(self._native.overrides)

    @property
    def input_delay_s(self) -> float:
        """The input delay in effect (s)."""
        return self._native.input_delay_s

    def __reduce__(self):
        return (_scenario_from_parts, (self.source_name, self.source_text, self.overrides))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __repr__(self) -> str:
        return repr(self._native)


def _scenario_from_parts(source_name: str, text: str, overrides: List[str]) -> Scenario:
    return Scenario(_lacs._scenario_from_parts(source_name, text, overrides))


def _as_scenario(scenario: Union[Scenario, str]) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str):
        return Scenario.from_toml(scenario)
    raise TypeError(f"expected a lacs.Scenario or a preset name / path, got {type(scenario).__name__}")


class RunResult:
    """The record of one closed-loop run.

    Attributes:
        columns: the ``trajectory.csv`` column names, in order, each ending in its unit
            (``t_s``, ``y1_rad``…, ``y_d1_rad``…, ``u1_N_m``…, ``r1_rad_s``…, the controller's
            signals such as ``r_tilde1_rad_s``, ``theta_hat1_N_m_per_rad_s``,
            ``sigma_hat1_N_m``, then ``r_max_rad_s`` and the plant state ``x_<name>_<unit>``;
            ``au`` where the plant gives no unit).
        t: output times (s), a NumPy array (the ``t_s`` column).
        metrics: the run metrics as in ``metrics.json`` (``rmsd_pct``, ``overshoot_pct``,
            ``settling_time_s``, ``final_error``, ``max_abs_u``, ``diverged_at_s``, …).
        status: ``completed``, ``diverged``, ``step-size-underflow``, ``step-budget-exhausted``
            or ``invalid-input``.
        reason: how the run ended, in words.
        at_s: when the run stopped early (s), ``None`` if it ran to the horizon.
        integrator: integrator work (``solver``, ``accepted_steps``, ``rejected_steps``,
            ``rhs_evaluations``, ``jacobians``, ``decompositions``, ``switches``,
            ``peak_history_steps``, ``adaptation_loop_rad_s``).
        summary: the whole ``metrics.json`` document (``lacs run --json`` without
            ``output_dir``).
        rust_wall_s: wall time (s) of the Rust run inside the call (the rest of the call's time
            is the Python overhead: argument and result conversion).

    ``result["y1_rad"]`` is one column (``result["y1"]``, the name without its unit, too, when
    it names one column); ``result.y``, ``result.y_d``, ``result.u``, ``result.r`` are 2-D
    arrays of shape (samples, channels).
    """

    def __init__(self, columns: Sequence[str], arrays: Sequence[np.ndarray], summary: str, stats: Dict[str, int]) -> None:
        """Built by :func:`run`."""
        self.columns: List[str] = list(columns)
        self._data: Dict[str, np.ndarray] = dict(zip(self.columns, arrays))
        self.summary: Dict[str, Any] = json.loads(summary)
        self.metrics: Dict[str, Any] = self.summary["metrics"]
        outcome = self.summary["outcome"]
        self.status: str = outcome["status"]
        self.reason: str = outcome["reason"]
        self.at_s: Optional[float] = outcome["at_s"]
        self.integrator: Dict[str, Any] = dict(self.summary["integrator"])
        self.integrator.update(stats)

    @property
    def t(self) -> np.ndarray:
        """Output times (s)."""
        return self._data["t_s"]

    def _name(self, column: str) -> Optional[str]:
        """The column called ``column``, or the one column ``column_<unit>``; else ``None``."""
        if column in self._data:
            return column
        matches = [c for c in self.columns if c.startswith(column + "_")]
        return matches[0] if len(matches) == 1 else None

    def __getitem__(self, column: str) -> np.ndarray:
        """One ``trajectory.csv`` column as a NumPy array, by its name with or without the unit."""
        name = self._name(column)
        if name is None:
            raise KeyError(column)
        return self._data[name]

    def __contains__(self, column: str) -> bool:
        return self._name(column) is not None

    def signal(self, prefix: str) -> np.ndarray:
        """The columns ``<prefix>1_<unit>``, ``<prefix>2_<unit>``, … stacked as (samples, channels)."""
        cols = []
        k = 1
        while (name := self._name(f"{prefix}{k}")) is not None:
            cols.append(self._data[name])
            k += 1
        if not cols:
            raise KeyError(prefix)
        return np.column_stack(cols)

    @property
    def y(self) -> np.ndarray:
        """Outputs, (samples, channels)."""
        return self.signal("y")

    @property
    def y_d(self) -> np.ndarray:
        """Desired outputs, (samples, channels)."""
        return self.signal("y_d")

    @property
    def u(self) -> np.ndarray:
        """Commanded control, (samples, inputs)."""
        return self.signal("u")

    @property
    def r(self) -> np.ndarray:
        """Tracking vector r as measured, (samples, channels)."""
        return self.signal("r")

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The columns as ``{name: array}`` in ``trajectory.csv`` order."""
        return dict(self._data)

    def to_pandas(self):
        """The trajectory as a ``pandas.DataFrame`` (needs pandas, which lacs does not require)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self._data, columns=self.columns)

    def __repr__(self) -> str:
        return f"RunResult({self.summary['scenario']!r}, {self.status}, {len(self.t)} samples)"


def run(scenario: Union[Scenario, str], horizon_s: Optional[float] = None) -> RunResult:
    """Runs the scenario's closed loop over its horizon (or ``horizon_s``) and returns the record.

    The same run as ``lacs run``: a divergence is a result (``status == "diverged"``), not an
    error. The GIL is released while the simulation runs.
    """
    sc = _as_scenario(scenario)
    columns, arrays, summary, stats, rust_wall_s = _lacs.run(sc._native, horizon_s)
    result = RunResult(columns, arrays, summary, stats)
    result.rust_wall_s = rust_wall_s
    return result


def critical_delay(
    scenario: Union[Scenario, str],
    max_delay: float = 0.5,
    bound: float = 10.0,
    scan: int = 50,
    tol: float = 5e-4,
    horizon: float = 20.0,
    max_steps: int = SEARCH_MAX_STEPS,
) -> Dict[str, Any]:
    """The largest input delay for which the response stays inside ``bound`` over ``horizon``.

    A coarse scan of ``scan`` intervals over [0, ``max_delay``] s, then bisection to ``tol`` s
    (Sec 2.5.5). Returns the document of ``lacs delay critical --json``: ``critical_delay_s``,
    ``scenario``, ``options`` and ``result`` (``first_unstable_s``, ``non_monotone``, ``scan``,
    ``simulations``, ``runs``, …). Defaults are the CLI's.
    """
    sc = _as_scenario(scenario)
    return json.loads(
        _lacs.critical_delay(sc._native, max_delay, bound, scan, tol, horizon, max_steps)
    )


def lti_margin(
    scenario: Union[Scenario, str],
    input_form: Optional[str] = None,
    omega_min: float = 1e-2,
    omega_max: float = 1e4,
    points: int = 1200,
    tau_max: float = 0.5,
) -> Dict[str, Any]:
    """The LTI estimate of the time-delay margin of Sec 3.2 for a fully actuated arm.

    Returns the document of ``lacs analyze lti-margin --json``: ``omega_gc_rad_s``,
    ``crossings_rad_s``, ``beta_sigma``, ``beta_sigma_db``, ``omega_beta_rad_s``, ``phi_m_rad``, ``phi_m_deg``
    (3.17), ``tau_m_s`` (3.18), ``nominally_stable``, ``nominal_rightmost_pole``,
    ``lti_delay_margin_s`` (the exact margin of the same linear loop) and ``linearization``.
    ``input_form`` is ``"torque"`` or ``"computed-torque"`` (default: the scenario's).
    """
    sc = _as_scenario(scenario)
    return json.loads(_lacs.lti_margin(sc._native, input_form, omega_min, omega_max, points, tau_max))


# sweeps ---------------------------------------------------------------------------------------

ParamsLike = Union[Mapping[str, Any], Iterable[Union[str, Tuple[str, Any]]]]


def _param_list(params: ParamsLike) -> List[Any]:
    if isinstance(params, str):
        return [params]
    if isinstance(params, Mapping):
        return [(_dotted(k), v) for k, v in params.items()]
    return [p if isinstance(p, str) else (p[0], p[1]) for p in params]


def _evaluate_points(definition: str, indices: List[int]) -> List[Tuple[str, int]]:
    """Evaluates sweep points in this process (what an executor runs; module-level so it pickles)."""
    from . import _lacs as native

    return native.sweep_evaluate(definition, list(indices))


class SweepResult:
    """The table of a sweep, one row per grid point in index order.

    Attributes:
        columns: ``index``, one column per swept key, then the metric columns (as in
            ``results.csv``).
        rows: the rows as dicts (``results.json``'s ``rows``).
        csv: the exact text of ``results.csv`` that ``lacs sweep`` writes for the same grid.
        json: the exact text of ``results.json``.
        spec: the sweep's spec (scenario hash, base overrides, parameters, metric options).
        simulations: simulations run to compute it.
    """

    def __init__(self, csv: str, json_text: str, simulations: int) -> None:
        """Built by :func:`sweep`."""
        self.csv: str = csv
        self.json: str = json_text
        doc = json.loads(json_text)
        self.spec: Dict[str, Any] = doc["spec"]
        self.columns: List[str] = list(doc["columns"])
        self.rows: List[Dict[str, Any]] = list(doc["rows"])
        self.simulations: int = simulations

    def __len__(self) -> int:
        return len(self.rows)

    def column(self, name: str) -> np.ndarray:
        """One column as a NumPy array (``None`` cells become NaN for numeric columns)."""
        values = [row[name] for row in self.rows]
        if all(v is None or isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            return np.array([np.nan if v is None else v for v in values], dtype=float)
        return np.array(values, dtype=object)

    def __getitem__(self, name: str) -> np.ndarray:
        """``self.column(name)``."""
        return self.column(name)

    def write(self, directory: Union[str, "os.PathLike[str]"]) -> None:
        """Writes ``results.csv`` and ``results.json`` into ``directory`` (created if missing)."""
        os.makedirs(directory, exist_ok=True)
        with open(os.path.join(directory, "results.csv"), "w", encoding="utf-8", newline="") as f:
            f.write(self.csv)
        with open(os.path.join(directory, "results.json"), "w", encoding="utf-8", newline="") as f:
            f.write(self.json)

    def to_pandas(self):
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.rows, columns=self.columns)

    def __repr__(self) -> str:
        return f"SweepResult({len(self.rows)} points, columns={self.columns})"


def sweep(
    scenario: Union[Scenario, str],
    params: ParamsLike,
    metric: Union[str, Sequence[str]] = "critical-delay",
    executor: Any = None,
    *,
    bound: float = 10.0,
    horizon: Optional[float] = None,
    tol: float = 5e-4,
    max_delay: float = 0.5,
    scan: int = 50,
    max_steps: int = SEARCH_MAX_STEPS,
    chunk_size: int = 1,
) -> SweepResult:
    """A parameter sweep over the cartesian product of ``params`` (first parameter slowest).

    Args:
        scenario: the scenario; its overrides are applied to every point (as ``--set``).
        params: ``{key: values}`` (a list / NumPy array of values, or a CLI value spec such as
            ``"1e3..1e6:log:4"`` or ``"10,20"``), or a list of CLI specs
            (``"gamma=1e3..1e6:log:4"``). Aliases: ``gamma``, ``bandwidth``, ``input-delay``,
            ``predictor-delay``. Float values are written with the shortest round-trip text.
        metric: one or more of ``critical-delay``, ``rmsd``, ``max-overshoot``,
            ``max-settling``, ``final-error``, ``max-u``, ``diverged-at``.
        executor: any ``concurrent.futures.Executor`` (e.g. a ``ProcessPoolExecutor`` or
            ``dask.distributed.Client.get_executor()``); point indices are shipped to it in
            chunks of ``chunk_size`` and each chunk is evaluated by Rust in the worker. With
            ``None`` the points run on the Rust thread pool of this process.
        bound, horizon, tol, max_delay, scan, max_steps: as ``lacs sweep``'s options (horizon:
            of every simulation; the critical delay uses 20 s without it, run metrics the
            scenario's horizon).

    Returns the table; ``result.csv`` and ``result.json`` are byte-identical to the
    ``results.csv`` / ``results.json`` of ``lacs sweep`` on the same grid, whatever the executor.
    """
    sc = _as_scenario(scenario)
    metrics = [metric] if isinstance(metric, str) else list(metric)
    definition = _lacs.sweep_define(
        sc._native, _param_list(params), metrics, bound, horizon, tol, max_delay, scan, max_steps
    )
    n, _columns = _lacs.sweep_shape(definition)
    if executor is None:
        evaluated = _lacs.sweep_evaluate(definition, list(range(n)))
    else:
        if chunk_size < 1:
            raise ValueError("chunk_size must be at least 1")
        chunks = [list(range(i, min(i + chunk_size, n))) for i in range(0, n, chunk_size)]
        futures = [executor.submit(_evaluate_points, definition, c) for c in chunks]
        evaluated = [cell for f in futures for cell in f.result()]
    cells = [c for c, _ in evaluated]
    simulations = sum(s for _, s in evaluated)
    csv, json_text = _lacs.sweep_assemble(definition, cells)
    return SweepResult(csv, json_text, simulations)
