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
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lacs
from ._lacs import AnalysisError, ScenarioError

__all__ = [
    "AnalysisError",
    "Plant",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SweepResult",
    "critical_delay",
    "graph_info",
    "hopf",
    "lti_margin",
    "network_conditions",
    "pade_bound",
    "presets",
    "run",
    "spectrum",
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

    A scenario is of one of two kinds (:attr:`kind`): ``"robot"`` (one plant, one
    controller) or ``"network"`` (arms on one ship over a communication graph, e.g. the preset
    ``net-sync``; a file with a top-level ``mode`` or a ``[graph]`` table). Both run with
    :func:`run` and take overrides on any of their keys.

    Scenarios pickle (as their source text and overrides), so they can be sent to other
    processes; a scenario with a plant written in Python (:meth:`with_plant`) does not.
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
        bare word such as ``"model-reference"``) or lists / NumPy arrays of numbers. A key
        overridden before is replaced, so ``overrides`` holds each key once.
        """
        merged: Dict[str, Any] = dict(overrides or {})
        merged.update({_dotted(k): v for k, v in kw.items()})
        return Scenario(self._native.with_overrides(merged))

    def with_plant(self, plant: "Plant", initial_state: Sequence[float]) -> "Scenario":
        """A copy whose plant is ``plant`` (written in Python), started at ``initial_state``.

        The controller, reference, delays and simulation settings stay this scenario's, so
        start from a scenario whose controller has as many channels as the plant measures
        (e.g. a file with an equation plant of the same shape). Overrides (:meth:`with_`) keep
        the plant; sweeps and pickling refuse it (they rebuild scenarios from text).
        """
        if not isinstance(plant, Plant):
            raise TypeError("plant must be a lacs.Plant (Plant.from_callable)")
        return Scenario(self._native.with_plant(plant._native, [float(x) for x in initial_state]))

    @property
    def kind(self) -> str:
        """``"robot"`` (one plant, one controller) or ``"network"`` (arms over a graph)."""
        return self._native.kind

    @property
    def python_plant(self) -> Optional[str]:
        """The name of the plant written in Python, if :meth:`with_plant` set one."""
        return self._native.python_plant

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
        if self.python_plant is not None:
            raise TypeError(
                "a scenario with a plant written in Python cannot be pickled (its callable stays "
                "in this process); run it here, or write the plant in the scenario file"
            )
        return (_scenario_from_parts, (self.source_name, self.source_text, self.overrides))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __repr__(self) -> str:
        return repr(self._native)


class Plant:
    """A plant written in Python, ẋ = f(t, x, u), for :meth:`Scenario.with_plant`.

    The equation plants of a scenario file (``model = "state-space"`` or ``"lagrangian"``,
    see ``docs/scenario.md``) are the fast path: they are compiled once and run without Python.
    A Python plant is for prototyping a model before writing it down as equations.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_lacs.Plant") -> None:
        """Wraps a native plant; use :meth:`from_callable`."""
        self._native = native

    @classmethod
    def from_callable(
        cls,
        f: Callable[[float, np.ndarray, np.ndarray], Any],
        n_states: int,
        n_inputs: int,
        *,
        channels: Optional[Sequence[Union[Tuple[int, int], int]]] = None,
        direct: Optional[int] = None,
        state_names: Optional[Sequence[str]] = None,
        name: str = "python",
        output_matrix: Optional[Any] = None,
        input_matrix: Optional[Any] = None,
    ) -> "Plant":
        """A plant whose right-hand side is ``f(t, x, u)``, returning ẋ (a NumPy array or any
        sequence of ``n_states`` floats); ``x`` and ``u`` arrive as fresh NumPy arrays.

        What the controller measures: ``channels`` for a Lagrangian plant, one entry per
        control input — ``(q, qd)`` state indices of an actuated position and its velocity
        (r = q̇ − q̇_d + λ (q − q_d), (2.49)) or ``v`` for a rate channel (r = v − v_d) — or
        ``direct`` (r = x[:direct], the Chapter 4 form; the default, with all states). For a
        plant in its tracking variable, ``output_matrix`` is D of y = D r (rows × channels;
        with ``controller.reference_gain`` the K_d y_d term of (4.69) uses it) and
        ``input_matrix`` the B (channels × inputs) the controller knows (default: I), as
        ``outputs`` and ``input_matrix`` of a ``model = "state-space"`` file give them.

        Cost: every right-hand-side evaluation is one Python call, with the GIL taken for it
        and released again (the integrator, delays and controller run in Rust without it).
        Measured by ``python/bench/python_plant.py`` on the (4.102) example (3 states, a
        plain-``math`` ``f``, 24 204 evaluations over 20 s): about 18 µs more per evaluation
        than the same plant written as equations (20.7 µs against 2.4 µs, 8.7× slower per
        evaluation, identical trajectories to 4e-15), on a 2-core x86-64 machine with a load
        average near 8 (other builds running); expect less on a quiet machine. The equation
        plants are the fast path.
        An exception raised by ``f`` (or a result of the wrong length) stops the run and is
        raised again by :func:`run`.
        """
        return cls(
            _lacs.Plant.from_callable(
                f, n_states, n_inputs, None if channels is None else list(channels), direct,
                None if state_names is None else list(state_names), name,
                None if output_matrix is None else np.asarray(output_matrix, dtype=float).tolist(),
                None if input_matrix is None else np.asarray(input_matrix, dtype=float).tolist(),
            )
        )

    @property
    def name(self) -> str:
        """The plant's name (the ``plant`` field of the run summary)."""
        return self._native.name

    @property
    def n_states(self) -> int:
        """State dimension."""
        return self._native.n_states

    @property
    def n_inputs(self) -> int:
        """Number of control inputs."""
        return self._native.n_inputs

    @property
    def channels(self) -> int:
        """Length of the tracking vector r the controller works with."""
        return self._native.channels

    @property
    def state_names(self) -> List[str]:
        """The state names (the run's ``x_<name>`` columns)."""
        return list(self._native.state_names)

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> np.ndarray:
        """ẋ = f(t, x, u) through the path a run takes (to check a callable before running)."""
        return np.array(self._native.rhs(float(t), [float(v) for v in x], [float(v) for v in u]))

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
        status: ``completed``, ``diverged``, ``step-size-underflow``,
            ``history-limit-reached``, ``step-budget-exhausted`` or ``invalid-input``.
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

    A network run (``kind == "network"``) has the columns of the network ``trajectory.csv``:
    ``t_s``, ``q_d1_rad``… (desired angles), then per arm i ``arm<i>_q<j>_rad`` (joint angles),
    ``arm<i>_r<j>_rad_s`` and ``arm<i>_u<j>_N_m``; ``result.arm(i, "q")`` stacks one arm's
    joints, and ``metrics`` holds the network metrics (``sync_error``, ``tracking_rmsd_pct``,
    ``consensus_reached``, ``max_abs_u``, …) as ``metrics.json`` does.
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

    @property
    def kind(self) -> str:
        """``"robot"`` or ``"network"``."""
        return self.summary["kind"]

    @property
    def arms(self) -> int:
        """Number of arms of a network run (0 for a single-robot run)."""
        k = 0
        while self._name(f"arm{k + 1}_q1") is not None:
            k += 1
        return k

    def arm(self, i: int, what: str = "q") -> np.ndarray:
        """Arm ``i``'s (1-based) ``q``, ``r`` or ``u`` of a network run, (samples, joints)."""
        if what not in ("q", "r", "u"):
            raise ValueError(f"what must be 'q', 'r' or 'u', got {what!r}")
        return self.signal(f"arm{i}_{what}")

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
    (Sec 2.5.5). Returns the document of ``lacs delay critical --json``: both readings of the
    critical delay, ``critical_delay_s`` (the first loss of boundedness) and
    ``largest_bounded_delay_s`` (the text's "largest value of d for which ‖q_a‖∞ < 10"; larger
    only when ``bounded_pockets``, the (first, last) bounded scan delays above the first loss,
    is not empty), ``scenario``, ``options`` and ``result`` (``first_unstable_s``,
    ``non_monotone``, ``scan``, ``simulations``, ``runs``, …). Defaults are the CLI's.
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
    continuation: bool = False,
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
        continuation: as ``lacs sweep --continuation``: each critical-delay search continues
            from the previous point along the last parameter, only each chain's first point
            scans. Work is then shipped in whole chains, ``chunk_size`` chains per task.

    Returns the table; ``result.csv`` and ``result.json`` are byte-identical to the
    ``results.csv`` / ``results.json`` of ``lacs sweep`` on the same grid, whatever the executor.
    """
    sc = _as_scenario(scenario)
    metrics = [metric] if isinstance(metric, str) else list(metric)
    definition = _lacs.sweep_define(
        sc._native, _param_list(params), metrics, bound, horizon, tol, max_delay, scan, max_steps,
        continuation,
    )
    n, _columns = _lacs.sweep_shape(definition)
    if executor is None:
        evaluated = _lacs.sweep_evaluate(definition, list(range(n)))
        cells = [c for c, _ in evaluated]
    else:
        if chunk_size < 1:
            raise ValueError("chunk_size must be at least 1")
        # whole chains per task, so that a continued search always follows its predecessor
        chains = _lacs.sweep_chains(definition)
        chunks = [
            [i for chain in chains[k : k + chunk_size] for i in chain]
            for k in range(0, len(chains), chunk_size)
        ]
        futures = [executor.submit(_evaluate_points, definition, c) for c in chunks]
        by_index = {i: cell for c, f in zip(chunks, futures) for i, cell in zip(c, f.result())}
        evaluated = [by_index[i] for i in range(n)]
        cells = [c for c, _ in evaluated]
    simulations = sum(s for _, s in evaluated)
    csv, json_text = _lacs.sweep_assemble(definition, cells)
    return SweepResult(csv, json_text, simulations)


# analyses of linear delay systems and networks ----------------------------------------------


def _system_params(params: Optional[Mapping[str, float]], kw: Mapping[str, float]) -> List[Tuple[str, float]]:
    merged: Dict[str, float] = dict(params or {})
    merged.update(kw)
    return [(k, float(v)) for k, v in merged.items()]


def spectrum(
    system: str = "scalar-l1",
    params: Optional[Mapping[str, float]] = None,
    *,
    tau: Optional[float] = None,
    count: int = 8,
    collocation: int = 24,
    **kw: float,
) -> Dict[str, Any]:
    """The ``count`` rightmost characteristic roots of a linear DDE z' = A0 z + Σ A_k z(t − τ_k).

    ``system`` is ``"scalar-l1"`` (the example of Sec 3.3, (3.26)–(3.27)), a system TOML file
    or TOML text (``a0`` and ``[[delayed]]`` matrices); ``params`` / keywords set its
    parameters (``gamma=800``, ``omega=10``), ``tau`` its single delay (s). Chebyshev
    collocation with ``collocation`` intervals, refined by Newton.

    Returns the document of ``lacs analyze spectrum --json`` — ``roots``: ``[{"re", "im",
    "residual"}]``, rightmost first — plus ``values``, the roots as a complex NumPy array.
    """
    doc = json.loads(_lacs.spectrum(system, _system_params(params, kw), tau, count, collocation))
    doc["values"] = np.array([complex(r["re"], r["im"]) for r in doc["roots"]], dtype=complex)
    return doc


def hopf(
    system: str = "scalar-l1",
    params: Optional[Mapping[str, float]] = None,
    *,
    param: str = "gamma",
    range: Tuple[float, float] = (1.0, 5000.0),
    tau_max: float = 1.0,
    seeds: int = 6,
    roots: int = 12,
    at: Optional[float] = None,
    **kw: float,
) -> Dict[str, Any]:
    """Curves of critical delay versus ``param`` by pseudo-arclength continuation of
    det Δ(jΩ) = 0 (Sec 3.3), over ``range`` and 0 < τ ≤ ``tau_max``.

    ``system`` and ``params`` are as in :func:`spectrum`; ``seeds`` parameter values and the
    ``roots`` rightmost roots are searched for crossings; with ``at``, the stable and unstable
    delay intervals along ``param = at`` are listed and checked against the spectrum.

    Returns the document of ``lacs analyze hopf --json``: ``folds`` (``[{param: p, "tau"}]``),
    ``branches`` (their count) and, with ``at``, ``at``, ``cuts`` (``tau``, ``omega_hopf``,
    ``crossing`` > 0 where stability is lost), ``intervals`` (``from_s``, ``to_s``,
    ``unstable_roots``) and ``spectrum_unstable_roots``; plus ``branch_points``, a NumPy array
    of rows (branch, p, τ, Ω) — the rows of the CLI's ``branches.csv``.
    """
    text, points = _lacs.hopf(
        system, _system_params(params, kw), param, (float(range[0]), float(range[1])),
        tau_max, seeds, roots, at,
    )
    doc = json.loads(text)
    doc["branch_points"] = np.array(points, dtype=float).reshape(-1, 4)
    return doc


def pade_bound(
    example: str = "ch4-unbounded",
    k: Optional[Sequence[float]] = None,
    *,
    rho: Optional[float] = None,
    order: int = 4,
    exact: bool = False,
    l1_tol: float = 1e-3,
) -> Dict[str, Any]:
    """The Padé lower bound ε_l on the time-delay margin of a Chapter 4 example (Sec 4.5).

    ``example`` is ``ch4-unbounded`` ((4.104)–(4.105)) or ``ch4-finite`` ((4.106)); ``k`` the
    filter bandwidths (rad/s, default 5, 10, …, 110); ``rho`` ρ_ref (default: the example's);
    ``order`` the (n, n) Padé order, or ``exact=True`` for the delay itself; ``l1_tol`` the
    relative gap of the certified L1 bounds.

    Returns the document of ``lacs analyze pade-bound --json``: ``rho_ic``, ``critical_k``
    (and ``_estimate``, ``_optimistic``) and ``eps_l``, one entry per bandwidth with ``k``,
    ``rho``, ``eps_l`` (safe), ``eps_l_estimate``, ``eps_l_optimistic``, ``eps_us`` (4.59) and
    the brackets ``f0``, ``rho_d0``, ``h0``, ``h_l``. Both readings of the initial-condition
    term ρ_ic b_ic: the L1 norm (4.50) (``rho_ic``) and the peak of e^{A_m t} r0
    (``free_response_peak``, as in (2.65)); ``best_rho`` (``k``, ``l1``, ``peak``) and per row
    ``best_rho``, ``rho_peak`` and ``eps_l_peak`` (``_estimate``, ``_optimistic``).
    """
    ks = [] if k is None else [float(x) for x in k]
    return json.loads(_lacs.pade_bound(example, ks, rho, order, exact, l1_tol))


def graph_info(graph: Union[str, Scenario]) -> Dict[str, Any]:
    """Facts of a communication graph: a preset (``fig6-3a``, ``fig7-1a``, ``fig7-1b``), a graph
    file, a network scenario file, or a network :class:`Scenario`.

    Returns the document of ``lacs graph info --json``: ``name``, ``nodes``, ``edges``,
    ``in_neighbours``, ``strongly_connected``, ``balanced``, ``has_spanning_tree``, ``leader``,
    ``laplacian`` (L = D − A_d), ``laplacian_eigenvalues`` ([re, im] pairs) and
    ``left_null_vector`` (unit 2-norm, positive; ``None`` without a spanning tree).
    """
    native = graph._native if isinstance(graph, Scenario) else os.fspath(graph)
    return json.loads(_lacs.graph_info(native))


def network_conditions(scenario: Union[Scenario, str]) -> Dict[str, Any]:
    """The stability conditions of Chapter 6 for a network scenario's graph, A_m, k and T.

    Returns the document of ``lacs network conditions --json``: ``scenario`` and
    ``conditions`` with ``razumikhin_ideal`` (6.18), ``razumikhin`` (6.55) (``holds``, ``a``,
    ``threshold``, ``margin``) and ``krasovskii`` (the LMI (6.67) with (6.69), (6.70):
    ``holds``, ``lmi_max_eigenvalue``, ``margin``, …).
    """
    return json.loads(_lacs.network_conditions(_as_scenario(scenario)._native))
