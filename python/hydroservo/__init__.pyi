# Type hints of the hydroservo package; the docstrings (units, errors) are in __init__.py.
import os
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str  # the CMake project's version, as `hydroservo --version` prints it

_Path = Union[str, os.PathLike[str]]
_Floats = Union[Sequence[float], npt.NDArray[np.float64]]
_Array = npt.NDArray[np.float64]
_Record = Tuple[_Floats, _Floats, _Floats]

class Scenario:
    """One run's description (plant, sensor, controller, reference, solver); a value."""
    def __init__(self) -> None:
        """The built-in default: the paper's closed loop (39 mm step, 1 s)."""
    @staticmethod
    def load(path: _Path) -> Scenario:
        """Reads a scenario file (TOML). FileNotFoundError, ValueError (file:line:column, key)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Scenario:
        """A scenario from the tables of a scenario file as a dict; checked as the file is."""
    def with_overrides(self, values: Mapping[str, float]) -> Scenario:
        """A copy with dotted keys ("plant.mass_kg") set, as `hydroservo sweep --vary` does."""
    def to_dict(self) -> Dict[str, Any]:
        """The keys set (by the file, the dict or overrides); absent keys take the defaults."""
    def to_toml(self) -> str:
        """to_dict() as scenario-file text."""
    @property
    def file(self) -> str: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def output_step_s(self) -> float: ...
    @property
    def plant_kind(self) -> str: ...

class SimulationResult:
    name: str
    frequency_hz: float
    names: List[str]
    metrics: Dict[str, Any]
    counters: Dict[str, Any]
    status: str
    warnings: List[str]
    def __getitem__(self, name: str) -> _Array: ...
    def __contains__(self, name: object) -> bool: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    @property
    def t_s(self) -> _Array: ...
    def to_pandas(self) -> Any: ...

@dataclass
class Linearization:
    A: _Array
    B: _Array
    C: _Array
    D: _Array
    num: _Array
    den: _Array
    third_order_num: _Array
    third_order_den: _Array
    velocity_gain_m_s_per_v: float
    flow_gain_m2_s: float
    flow_pressure_m3_per_s_pa: float
    friction_slope_n_s_per_m: float
    hydraulic_natural_frequency_rad_s: float
    hydraulic_damping_ratio: float
    separation: float
    third_order_fair: bool

class SimulationError(RuntimeError):
    status: str
    time_s: float
    result: SimulationResult
    def __init__(self, message: str, status: str, time_s: float, result: SimulationResult) -> None: ...

def simulate(scenario: Union[Scenario, _Path]) -> SimulationResult: ...
def experiment(
    scenario: Union[Scenario, _Path],
    signal: str = ...,
    frequencies_hz: _Floats = ...,
    amplitude_v: float = ...,
    periods: int = ...,
    settle_s: float = ...,
    chirp_duration_s: float = ...,
    hold_kp_v_per_m: float = ...,
) -> List[SimulationResult]: ...
def params(scenario: Union[Scenario, _Path], spool_position_m: float = ..., load_pressure_pa: float = ...) -> Dict[str, Any]: ...
class PlantLinearization:
    kind: str
    A: _Array
    B: _Array
    C: _Array
    D: _Array
    num: _Array
    den: _Array
    states: List[str]
    operating_point: Dict[str, float]
    warnings: List[str]

def linearize(
    scenario: Union[Scenario, _Path],
    spool_position_m: Optional[float] = ...,
    load_pressure_pa: Optional[float] = ...,
    velocity_m_s: float = ...,
    position_m: Optional[float] = ...,
) -> Union[Linearization, PlantLinearization]: ...
def analyze(
    num: _Floats,
    den: _Floats,
    controller: Optional[Mapping[str, float]] = ...,
    rise_limits: Tuple[float, float] = ...,
    settling_threshold: float = ...,
) -> Dict[str, Any]: ...
def step_response(
    num: _Floats, den: _Floats, t_final_s: Optional[float] = ..., points: int = ...
) -> Tuple[_Array, _Array]: ...
def bode(num: _Floats, den: _Floats, w_rad_s: _Floats) -> Tuple[_Array, _Array]: ...
def c2d(
    num: _Floats, den: _Floats, sample_time_s: float, method: str = ..., prewarp_rad_s: float = ...
) -> Tuple[_Array, _Array]: ...
def identify(
    t_s: _Floats,
    u: _Floats,
    y: _Floats,
    order: Union[int, Tuple[int, int]] = ...,
    integrator: bool = ...,
    zeros: int = ...,
    skip_s: Optional[float] = ...,
    detrend: str = ...,
    more_records: Sequence[_Record] = ...,
    validation: Optional[_Record] = ...,
) -> Dict[str, Any]: ...
def identify_files(
    files: Union[_Path, Sequence[_Path]],
    order: Union[int, Tuple[int, int]] = ...,
    integrator: bool = ...,
    zeros: int = ...,
    skip_s: Optional[float] = ...,
    detrend: str = ...,
    time: str = ...,
    input: str = ...,
    output: str = ...,
    time_unit: Optional[str] = ...,
    validation: Optional[_Path] = ...,
) -> Dict[str, Any]: ...
def sweep(
    scenario: Union[Scenario, _Path],
    vary: Optional[Mapping[str, _Floats]] = ...,
    monte_carlo: int = ...,
    spread: Optional[Mapping[str, float]] = ...,
    seed: int = ...,
    jobs: int = ...,
) -> Dict[str, Any]: ...
def controller_kinds() -> List[Dict[str, Any]]: ...
def compare(scenario: Union[Scenario, _Path], controllers: Optional[Sequence[str]] = ...) -> List[Dict[str, Any]]: ...
def tune(
    scenario: Union[Scenario, _Path],
    controller: Optional[str] = ...,
    min_gain_margin_db: float = ...,
    min_phase_margin_deg: float = ...,
    max_evaluations: int = ...,
    loop: str = ...,
) -> Dict[str, Any]: ...
