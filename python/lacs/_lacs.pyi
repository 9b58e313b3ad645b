"""Type stubs of the native module `lacs._lacs` (PyO3). Use the `lacs` package's API instead."""

from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np

SEARCH_MAX_STEPS: int

class ScenarioError(Exception):
    """A scenario that cannot be read or validated, with its location."""

    file: str
    line: int
    column: int
    key: str
    message: str
    excerpt: str

class AnalysisError(Exception):
    """An analysis that could not be carried out."""

class Scenario:
    """A validated scenario (source text + overrides)."""

    @staticmethod
    def preset(name: str) -> "Scenario": ...
    @staticmethod
    def from_toml(path_or_text: str, name: Optional[str] = None) -> "Scenario": ...
    def with_overrides(self, overrides: Dict[str, Any]) -> "Scenario": ...
    def to_toml(self) -> str: ...
    def get(self, key: str) -> Any: ...
    def plant_parameters(self) -> Dict[str, Tuple[Any, str, str]]: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def source_name(self) -> str: ...
    @property
    def source_text(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def input_delay_s(self) -> float: ...
    @property
    def kind(self) -> str: ...
    @property
    def python_plant(self) -> Optional[str]: ...
    def with_plant(self, plant: "Plant", initial_state: List[float]) -> "Scenario": ...

class Plant:
    """A plant written in Python, ẋ = f(t, x, u)."""

    @staticmethod
    def from_callable(
        f: Callable[[float, np.ndarray, np.ndarray], Any],
        n_states: int,
        n_inputs: int,
        channels: Optional[List[Union[Tuple[int, int], int]]] = None,
        direct: Optional[int] = None,
        state_names: Optional[List[str]] = None,
        name: str = "python",
        output_matrix: Optional[List[List[float]]] = None,
        input_matrix: Optional[List[List[float]]] = None,
    ) -> "Plant": ...
    @property
    def name(self) -> str: ...
    @property
    def n_states(self) -> int: ...
    @property
    def n_inputs(self) -> int: ...
    @property
    def channels(self) -> int: ...
    @property
    def state_names(self) -> List[str]: ...
    def rhs(self, t: float, x: List[float], u: List[float]) -> List[float]: ...

def _scenario_from_parts(source_name: str, text: str, overrides: List[str]) -> Scenario: ...
def presets() -> List[Tuple[str, str]]: ...
def run(
    scenario: Scenario, horizon_s: Optional[float]
) -> Tuple[List[str], List[np.ndarray], str, Dict[str, int], float]: ...
def critical_delay(
    scenario: Scenario,
    max_delay: float = 0.5,
    bound: float = 10.0,
    scan: int = 50,
    tol: float = 5e-4,
    horizon: float = 20.0,
    max_steps: int = ...,
) -> str: ...
def lti_margin(
    scenario: Scenario,
    input_form: Optional[str] = None,
    omega_min: float = 1e-2,
    omega_max: float = 1e4,
    points: int = 1200,
    tau_max: float = 0.5,
) -> str: ...
def sweep_define(
    scenario: Scenario,
    params: List[Any],
    metrics: List[str],
    bound: float = 10.0,
    horizon: Optional[float] = None,
    tol: float = 5e-4,
    max_delay: float = 0.5,
    scan: int = 50,
    max_steps: int = ...,
    continuation: bool = False,
) -> str: ...
def sweep_shape(definition: str) -> Tuple[int, List[str]]: ...
def sweep_chains(definition: str) -> List[List[int]]: ...
def sweep_evaluate(definition: str, indices: List[int]) -> List[Tuple[str, int]]: ...
def sweep_assemble(definition: str, cells: List[str]) -> Tuple[str, str]: ...
def thread_count() -> int: ...
def spectrum(
    system: str,
    params: List[Tuple[str, float]],
    tau: Optional[float] = None,
    count: int = 8,
    collocation: int = 24,
) -> str: ...
def hopf(
    system: str,
    params: List[Tuple[str, float]],
    param: str = "gamma",
    range: Tuple[float, float] = (1.0, 5000.0),
    tau_max: float = 1.0,
    seeds: int = 6,
    roots: int = 12,
    at: Optional[float] = None,
) -> Tuple[str, List[Tuple[int, float, float, float]]]: ...
def pade_bound(
    example: str,
    k: List[float] = ...,
    rho: Optional[float] = None,
    order: int = 4,
    exact: bool = False,
    l1_tol: float = 1e-3,
) -> str: ...
def graph_info(graph: Union[str, Scenario]) -> str: ...
def network_conditions(scenario: Scenario) -> str: ...
