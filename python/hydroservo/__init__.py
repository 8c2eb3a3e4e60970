"""hydroservo: electro-hydraulic servo systems, the C++ library from Python.

SI units everywhere (m, s, Pa, V, N) and in every name that carries one. Bad input raises
ValueError (the CLI's message: file, line, key and the rule; an option by its keyword), a missing
file FileNotFoundError, a scenario that is neither a Scenario nor a path TypeError,
a run that cannot go on (diverged, step size collapse) SimulationError, a RuntimeError that
carries its status and the signals up to the stop. Polynomial coefficients are
highest power first, as numpy.polyval and scipy.signal take them.

    import hydroservo as hs
    s = hs.Scenario.load("examples/paper_mcu.toml").with_overrides({"plant.mass_kg": 20})
    r = hs.simulate(s)
    r["position_m"], r.t_s, r.metrics["rise_time_s"], r.counters["steps"]
"""

from __future__ import annotations

import atexit
import os
import threading
import warnings
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

try:
    from . import _core
except ImportError as e:  # the package's Python files without its compiled part
    _here = os.path.dirname(os.path.abspath(__file__))
    raise ImportError(
        f"hydroservo's compiled module _core is not in {_here} or does not load ({e}); build it "
        "for this interpreter with `cmake --build build/release --target _core` (or the whole "
        "tree) and put build/release/python on PYTHONPATH") from e
from ._core import Scenario, __version__

__all__ = [
    "Scenario",
    "SimulationResult",
    "SimulationError",
    "Linearization",
    "simulate",
    "experiment",
    "params",
    "controller_kinds",
    "linearize",
    "analyze",
    "step_response",
    "bode",
    "c2d",
    "identify",
    "identify_files",
    "sweep",
    "compare",
    "PlantLinearization",
    "tune",
]

Path = Union[str, "os.PathLike[str]"]


class SimulationResult:
    """One run: its signals on the output grid, its metrics and the solver's counters.

    result["position_m"]  a signal (numpy float64 array; names in result.names: t_s,
                          reference_m, the plant's states, command_v, the plant's outputs,
                          each with its unit in its name)
    result.t_s            the time grid (s)
    result.metrics        the CLI's metrics.json without "solver": rise_time_s, settling_time_s,
                          overshoot_percent, steady_state_error_m, ... (None where one does not
                          apply)
    result.counters       steps, rejected_steps, rhs_evaluations, controller_samples,
                          spool_stop_events, method
    result.status         why the run ended: "completed" (as metrics.json's "status"); a
                          SimulationError's result names its stop instead ("non_finite_state",
                          "out_of_bounds", "step_collapse", "too_much_work", "solver_failure")
    result.warnings       what `hydroservo simulate` warns of on stderr (a likely unit slip, a
                          press cycle that did not hold its force, end-stop contacts, ...):
                          simulate() also raises each as a RuntimeWarning
    """

    def __init__(self, names: List[str], signals: Dict[str, np.ndarray], metrics: Dict[str, Any],
                 name: str = "", frequency_hz: float = float("nan")):
        self.name = name  # an experiment's run: "multisine", "sine_2.5hz", "chirp"
        self.frequency_hz = frequency_hz  # its sine's frequency, else its lowest line
        self.names = list(names)
        self._signals = signals
        self.counters = dict(metrics.pop("solver"))
        self.warnings = list(metrics.pop("warnings", []))
        self.status = metrics.get("status", "completed")
        self.metrics = metrics

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._signals[name]
        except KeyError:
            raise KeyError(f"no signal {name!r}; the run has {', '.join(self.names)}") from None

    def __contains__(self, name: object) -> bool:
        return name in self._signals

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.t_s)

    @property
    def t_s(self) -> np.ndarray:
        """The output grid (s)."""
        return self._signals["t_s"]

    def to_pandas(self):
        """The signals as a pandas.DataFrame indexed by t_s (needs pandas, not a dependency)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("to_pandas() needs pandas (Debian: apt install python3-pandas)") from e
        return pd.DataFrame({n: self._signals[n] for n in self.names}).set_index("t_s")

    def __repr__(self) -> str:
        return f"<hydroservo.SimulationResult {len(self)} rows: {', '.join(self.names)}>"


class SimulationError(RuntimeError):
    """A run that cannot go on: the message names the time, the state and the likely cause.

    status   why it stopped: "non_finite_state", "out_of_bounds", "step_collapse",
             "too_much_work" or "solver_failure"
    time_s   when it stopped (s)
    result   the SimulationResult so far: its signals up to the stop, the last row at time_s (the
             state there, possibly not finite), its counters; no metrics
    """

    def __init__(self, message: str, status: str, time_s: float, result: SimulationResult):
        super().__init__(message)
        self.status = status
        self.time_s = time_s
        self.result = result


def _completed(result: SimulationResult) -> SimulationResult:
    """The result of a run that completed; else its SimulationError, raised."""
    if result.status != "completed":
        message = result.metrics.pop("message")
        raise SimulationError(message, result.status, result.metrics.pop("end_time_s"), result)
    return result


def _as_scenario(scenario: Union[Scenario, Path], function: str) -> Scenario:
    """A Scenario as given, or read from a path; else a TypeError naming the public function."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(os.fspath(scenario))
    raise TypeError(f"{function}(): scenario must be a hydroservo.Scenario or the path of a "
                    f"scenario file, not {type(scenario).__name__}")


def simulate(scenario: Union[Scenario, Path]) -> SimulationResult:
    """Runs the scenario (the GIL released) and returns its signals, metrics and counters.

    The same engine and the same numbers as `hydroservo simulate` writes to signals.csv and
    metrics.json, bit for bit. Raises SimulationError (a RuntimeError) when the run cannot go on (the message names
    the time, the state and the likely cause): a SimulationError, its status and partial result
    attached.
    """
    names, signals, metrics = _core._simulate(_as_scenario(scenario, "simulate"))
    result = _completed(SimulationResult(names, signals, metrics))
    for message in result.warnings:
        warnings.warn(message, RuntimeWarning, stacklevel=2)
    return result


def experiment(
    scenario: Union[Scenario, Path],
    signal: str = "multisine",
    frequencies_hz: Sequence[float] = tuple(np.arange(1.0, 6.01, 0.5)),
    amplitude_v: float = 1.0,
    periods: int = 10,
    settle_s: float = 1.0,
    chirp_duration_s: float = 20.0,
    hold_kp_v_per_m: float = 0.0,
) -> List[SimulationResult]:
    """Identification experiments on the scenario's plant, as `hydroservo experiment`: signal
    "sine" (one run per frequency, command amplitude_v cos(2 pi f t)), "multisine" (Schroeder
    phases over frequencies_hz (Hz), peak amplitude_v (V), periods common periods after settle_s
    (s)) or "chirp" (chirp_duration_s); open loop, or held about its start by u = excitation -
    hold_kp_v_per_m x. One SimulationResult per run, its input command_v, its output position_m."""
    runs = _core._experiment(_as_scenario(scenario, "experiment"), signal, frequencies_hz, amplitude_v, periods, settle_s,
                             chirp_duration_s, hold_kp_v_per_m)
    return [_completed(SimulationResult(names, signals, metrics, name, f))
            for name, f, names, signals, metrics in runs]


def params(scenario: Union[Scenario, Path], spool_position_m: float = 0.0, load_pressure_pa: float = 0.0) -> dict:
    """The plant's parameters, their units and the derived quantities, as `hydroservo params
    --json` prints them: {"kind", "parameters", "units", "derived"}. The valve coefficients
    (flow_gain_m2_s, flow_pressure_coefficient_m3_per_s_pa) are at the operating point
    spool_position_m (m), load_pressure_pa (Pa); the two-chamber plant has none."""
    return _core._params(_as_scenario(scenario, "params"), spool_position_m, load_pressure_pa)


@dataclass
class Linearization:
    """The 5-state model linearized at an operating point: x' = A x + B u, y = C x + D u with
    the valve command u (V) and the position y (m), states as deviations of the plant's; the
    transfer function num/den (m/V, scipy.signal's order) and the paper's third-order reduction
    K w^2 / (s (s^2 + 2 zeta w s + w^2)) (third_order_num/den). outputs: the transfer functions
    `analyze --output` takes, {"position", "force" (A P_L), "load_pressure"}, each {num, den,
    unit (per V)}."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    num: np.ndarray
    den: np.ndarray
    third_order_num: np.ndarray
    third_order_den: np.ndarray
    velocity_gain_m_s_per_v: float
    flow_gain_m2_s: float
    flow_pressure_m3_per_s_pa: float
    friction_slope_n_s_per_m: float
    hydraulic_natural_frequency_rad_s: float
    hydraulic_damping_ratio: float
    separation: float
    third_order_fair: bool
    outputs: dict


def linearize(
    scenario: Union[Scenario, Path],
    spool_position_m: Optional[float] = None,
    load_pressure_pa: Optional[float] = None,
    velocity_m_s: float = 0.0,
    position_m: Optional[float] = None,
) -> Union[Linearization, "PlantLinearization"]:
    """The scenario's plant linearized at an operating point, as `hydroservo analyze --linearize`.

    The paper's load-pressure plant: at spool_position_m (m), load_pressure_pa (Pa), velocity_m_s
    (m/s), each 0 when not given; returns a Linearization (with the third-order reduction).
    ValueError for |P_L| >= P_s or a position_m (that plant does not depend on it).

    The two-chamber plant: at the steady motion through position_m (m, default 0: mid-stroke) at
    velocity_m_s (m/s, > 0 extends), found as `analyze --linearize` finds it; returns a
    PlantLinearization with the operating point and the warnings (a valve edge at the point, where
    the extending and retracting gains differ). ValueError for spool_position_m or
    load_pressure_pa (they follow from the motion), a motion faster than the valve, or a point
    that is no unique steady state."""
    d = _core._linearize(_as_scenario(scenario, "linearize"), spool_position_m, load_pressure_pa, position_m, velocity_m_s)
    if d["kind"] == "load_pressure":
        del d["kind"]
        return Linearization(**d)
    return PlantLinearization(**d)


@dataclass
class PlantLinearization:
    """A plant other than the paper's linearized at a steady motion: x' = A x + B u, y = C x + D u
    with the command u (V) and the position y (m), states (named in `states`) as deviations from
    the operating point; num/den the transfer function (m/V, highest power first). kind is the
    plant kind, operating_point the states and command_v at the point, warnings what holds the
    model to one direction of motion. outputs: the transfer functions `analyze --output` takes,
    position, force (A1 P1 - A2 P2), cap_pressure, rod_pressure, load_pressure, each {num, den,
    unit (per V)}."""

    kind: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    num: np.ndarray
    den: np.ndarray
    states: List[str]
    operating_point: dict
    warnings: List[str]
    outputs: dict


def analyze(
    num: Sequence[float],
    den: Sequence[float],
    controller: Optional[Mapping[str, float]] = None,
    rise_limits: Tuple[float, float] = (0.1, 0.9),
    settling_threshold: float = 0.02,
) -> dict:
    """Poles, zeros, step metrics and margins of the plant num/den, alone or in the loop
    C(s) = kp + ki/s + kd s/(tf_s s + 1) with unity negative feedback, as `hydroservo analyze
    --json`: {"open_loop", "closed_loop", "routh"}.

    controller: {"kp": V/m, "ki": V/(m s), "kd": V s/m, "tf_s": s}, absent keys 0 (the paper's
    PD: {"kp": ..., "kd": ...}). Each system: num, den, poles and zeros (complex arrays), stable,
    dc_gain (None when infinite), step {rise_time_s, settling_time_s, overshoot_percent, peak,
    peak_time_s (None: approached as t -> inf), steady_state}; the open loop also margins
    {gain_margin_db, phase_crossover_rad_s, phase_margin_deg, gain_crossover_rad_s,
    delay_margin_s, all_gain_margins, all_phase_margins} (None where infinite). routh: stable,
    rhp_roots and, for a PD on a third-order plant, kp_stable_range (V/m)."""
    return _core._analyze(num, den, controller, tuple(rise_limits), settling_threshold)


def step_response(
    num: Sequence[float], den: Sequence[float], t_final_s: Optional[float] = None, points: int = 1001
) -> Tuple[np.ndarray, np.ndarray]:
    """The exact step response (matrix exponential) of num/den on points instants from 0 to
    t_final_s (s; default: long enough to show it): (t_s, y)."""
    return _core._step_response(num, den, t_final_s, points)


def bode(num: Sequence[float], den: Sequence[float], w_rad_s: Sequence[float]) -> Tuple[np.ndarray, np.ndarray]:
    """The frequency response of num/den at w_rad_s (rad/s): (magnitude_db, phase_deg), the phase
    unwrapped (it starts at -90 deg per integrator)."""
    return _core._bode(num, den, w_rad_s)


def c2d(
    num: Sequence[float],
    den: Sequence[float],
    sample_time_s: float,
    method: str = "zoh",
    prewarp_rad_s: float = 0.0,
) -> Tuple[np.ndarray, np.ndarray]:
    """num/den discretized with sample time sample_time_s (s): (num_z, den_z), monic denominator,
    highest power of z first. method: zoh, foh, tustin (or scipy's name, bilinear; prewarp_rad_s
    rad/s), backward_euler, matched."""
    return _core._c2d(num, den, sample_time_s, method, prewarp_rad_s)


def _order_range(order: Union[int, Tuple[int, int]]) -> Tuple[int, int]:
    """order=N or order=(low, high) as the pair the module takes."""
    if isinstance(order, tuple):
        if len(order) != 2:
            raise ValueError(f"order={order!r}: give an order N or a range (low, high)")
        return order[0], order[1]
    return order, order


def identify(
    t_s: Sequence[float],
    u: Sequence[float],
    y: Sequence[float],
    order: Union[int, Tuple[int, int]] = 3,
    integrator: bool = False,
    zeros: int = 0,
    skip_s: Optional[float] = None,
    detrend: str = "initial",
    more_records: Sequence[Tuple[Sequence[float], Sequence[float], Sequence[float]]] = (),
    validation: Optional[Tuple[Sequence[float], Sequence[float], Sequence[float]]] = None,
) -> dict:
    """Fits a continuous transfer function to the record t_s (s, increasing), u (input), y
    (output), as `hydroservo identify`: the frequency response at the excited lines, a
    frequency-domain fit, then output error on the time data (the GIL released).

    order: denominator degree, the integrator included (eq. 11: 3 with integrator=True), or a range
    (low, high): each order fitted, the lowest AIC kept, as `identify --order LOW:HIGH`; zeros:
    numerator degree (at most order - 1 for each order of a range); skip_s: transient left out of the frequency estimates (s); detrend: none,
    initial, mean or linear. more_records: further (t_s, u, y) estimation records; validation: one
    record the model is checked on.
    Returns {"num", "den", "poles" (complex), "order", "zeros" (the chosen structure's),
    "fit_percent", "records", "validation", "order_selection" (per order of the range: "poles",
    "zeros", "fit_percent", "validation_fit_percent", "aic", "recommended"), "frequency_fit_num",
    "frequency_fit_den" (the output-error fit's start: the frequency-domain fit, or SRIVC's on
    the time-domain path), "output_error_iterations", "output_error_status" ("converged_cost",
    "converged_step", "converged_cost_and_step", "converged_gradient", "converged_to_rounding",
    "evaluation_limit" or "failed": a warning when not converged), "decimation" (records of more
    than a million samples in all are fitted on every decimation-th sample, 1 otherwise),
    "warnings"}."""
    records = [(t_s, u, y), *more_records]
    low, high = _order_range(order)
    return _core._identify_arrays(records, validation, low, high, zeros, integrator, skip_s, detrend)


def identify_files(
    files: Union[Path, Sequence[Path]],
    order: Union[int, Tuple[int, int]] = 3,
    integrator: bool = False,
    zeros: int = 0,
    skip_s: Optional[float] = None,
    detrend: str = "initial",
    time: str = "t_s",
    input: str = "command_v",
    output: str = "position_m",
    time_unit: Optional[str] = None,
    validation: Optional[Path] = None,
) -> dict:
    """identify() on CSV records (hydroservo's signals.csv or a rig's log): the columns time,
    input and output; time_unit "s" or "ms" (default: the unit the header states, else s).
    ValueError names the file, line and column of a bad value; FileNotFoundError a missing file."""
    if isinstance(files, (str, os.PathLike)):
        files = [files]
    low, high = _order_range(order)
    return _core._identify_files(
        [os.fspath(f) for f in files],
        None if validation is None else os.fspath(validation),
        low, high, zeros, integrator, skip_s, detrend, time, input, output, time_unit)


class _StudiesAtExit:
    """The sweeps under way, stopped when the interpreter exits: a daemon thread still in the
    library when the interpreter finalizes would abort the process and lose its buffered output.
    At exit each sweep stops after the runs under way (SystemExit in its thread, which threading
    ignores), and the exit waits for them."""

    def __init__(self) -> None:
        self.exiting = False
        self.running = 0
        self.changed = threading.Condition()

    def __enter__(self) -> "_StudiesAtExit":
        with self.changed:
            self.running += 1
        return self

    def __exit__(self, *_: Any) -> None:
        with self.changed:
            self.running -= 1
            self.changed.notify_all()

    def stop_requested(self) -> bool:
        return self.exiting

    def stop_all(self, timeout_s: float = 60.0) -> None:
        with self.changed:
            self.exiting = True
            self.changed.wait_for(lambda: self.running == 0, timeout_s)


_studies = _StudiesAtExit()
atexit.register(_studies.stop_all)


def sweep(
    scenario: Union[Scenario, Path],
    vary: Optional[Mapping[str, Sequence[float]]] = None,
    monte_carlo: int = 0,
    spread: Optional[Mapping[str, Union[float, Tuple[float, str]]]] = None,
    seed: int = 1,
    jobs: int = 1,
    redesign: bool = False,
    corners: bool = False,
) -> Dict[str, np.ndarray]:
    """A parameter study, as `hydroservo sweep`: every combination of vary's values (dotted keys,
    "plant.mass_kg": [10, 20, 40], the first key varying slowest), or monte_carlo draws of
    nominal (1 + relative N(0, 1)) for each spread key (relative standard deviation) from seed
    (a value (relative, shape) draws by shape: "normal", "truncated_normal" within 3 sigma,
    "uniform" with relative the half width, "lognormal" with the same mean and deviation but
    never a change of sign), or with corners=True the 2^k runs of each spread key at nominal
    (1 +- relative);
    on jobs threads, the GIL released, Ctrl-C stops it cleanly (KeyboardInterrupt). The
    controller's designed values are designed once, on the nominal scenario (redesign=True:
    for each run's own plant).

    Returns a dict of numpy columns, one entry per run: run, each varied key, rise_time_s,
    settling_time_s, overshoot_percent, steady_state_error_m, peak_speed_m_s,
    max_abs_load_pressure_pa, final_position_m, rms_tracking_error_m, max_tracking_error_m (NaN
    where a metric does not apply or the run failed), steps, rhs_evaluations, solver (list of
    str: the method that ran, auto's choice, "dopri5+spool" for dopri5 with the spool in closed
    form; "" for a failed run), verdict (list of str: settled, oscillating, unsettled, failed, ""
    where there is no step to judge), oscillation_amplitude_m and oscillation_frequency_hz,
    pump_work_j (the pump's or constant supply's work, J: metrics.json's energy; NaN for a
    failed run), max_cap_pressure_pa, max_rod_pressure_pa, max_abs_piston_force_n (a plant with
    chambers), press_worst_error_n, press_peak_force_n (a press cycle; NaN otherwise, as
    metrics.json's chambers and press), press_verdict (list of str: held, not_reached, not_held, "" for another controller), stop
    (list of str: why a run stopped before its end, as SimulationError.status names it:
    non_finite_state, out_of_bounds, step_collapse, too_much_work, solver_failure; "" for a run
    that completed or was refused before it started) and error (list of str, "" for a run that
    succeeded)."""
    with _studies:
        return _core._sweep(_as_scenario(scenario, "sweep"), dict(vary or {}), monte_carlo,
                            dict(spread or {}), corners, seed, jobs, redesign,
                            _studies.stop_requested)


def controller_kinds() -> List[dict]:
    """Every `[controller] kind` the scenario reader accepts: one dict per kind with its name,
    description and keys (each with key, unit, rule, default and description, as text), the table
    the reader checks a scenario's [controller] against."""
    return _core._controller_kinds()


def compare(scenario: Union[Scenario, Path],
            controllers: Union[str, Sequence[str], None] = None) -> List[dict]:
    """Each controller (pd, pid, statefb, smc, fl; None: every one the plant supports) in the
    scenario's microcontroller on the scenario's step (or a 39 mm one) and the press stroke, as
    `hydroservo compare`: one dict per controller with its origin ("file": the scenario's own
    controller as given; "paper": the paper's PD gains; "designed"), the gains that ran, its step_verdict (settled, oscillating,
    unsettled), its step and press metrics and control_effort_v (RMS valve command on the press
    stroke, V)."""
    if isinstance(controllers, str):  # one name, not its letters
        controllers = [controllers]
    return _core._compare(_as_scenario(scenario, "compare"), list(controllers or []))


def tune(
    scenario: Union[Scenario, Path],
    controller: Optional[str] = None,
    min_gain_margin_db: float = 6.0,
    min_phase_margin_deg: float = 45.0,
    max_evaluations: int = 150,
    loop: str = "position",
) -> dict:
    """As `hydroservo tune`: the gains that minimize the ITAE of the loop's runs on the nonlinear
    model subject to gain and phase margins of the linearized loop on each of its models.

    loop "position": controller "pd" or "pid", None for the scenario controller's own family
    (started from its gains); "force": the press cycle's force PI. Returns kind, each gain by its
    scenario key (kp_v_per_m, ...; force_kp_v_per_n, ...) with initial_<key>, the smallest
    margins and each model's (models), feasible, infeasibility, notes and how the search ended
    (search_status: "converged_step", "converged_objective", "evaluation_limit",
    "roundoff_limited" or "failed"; message, in words); for the position loop also kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m."""
    return _core._tune(_as_scenario(scenario, "tune"), controller or "", min_gain_margin_db, min_phase_margin_deg,
                       max_evaluations, loop)
