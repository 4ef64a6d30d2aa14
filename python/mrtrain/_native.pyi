# Type stubs of the Rust extension `mrtrain._native` (crates/pybind), written by hand and
# checked against the runtime signatures by python/tests/test_stubs.py. SI units throughout.
import os
from typing import (
    Any,
    Callable,
    Dict,
    Final,
    Iterable,
    List,
    Mapping,
    Optional,
    Sequence,
    SupportsFloat,
    Tuple,
    Union,
    final,
)

import numpy as np
import numpy.typing as npt

# A real-valued argument: a number, or a 1-d array/sequence of numbers (float, int or bool).
_Real = Union[SupportsFloat, npt.ArrayLike]
_Float1d = npt.NDArray[np.float64]
# A configuration: a dict of the serde schema, TOML text, or the path of a TOML file.
_Config = Union[Mapping[str, Any], str, os.PathLike[str]]

__all__ = [
    "__version__",
    "DamperParams",
    "Damper",
    "HysteresisLoop",
    "DamperModel",
    "DamperFit",
    "fit_damper",
    "simulate_damper",
    "estimate_velocity_amplitude",
    "hysteresis_loop",
    "inverse_current",
    "passive_off_force",
    "is_dissipative",
    "velocity_amplitude",
    "internal_state_from_force",
    "ComfortIndex",
    "LateralComfort",
    "ContinuousComfort",
    "SperlingIndex",
    "weight",
    "weighting_magnitude",
    "window_rms",
    "n_mv",
    "lateral_comfort",
    "continuous_comfort",
    "sperling",
    "welch_psd",
    "sample_rate_from_time",
    "Controller",
    "Command",
    "ControllerRun",
    "MODE_FORCE_FEEDBACK",
    "MODE_OBSERVER",
    "MODE_OBSERVER_TAKEOVER",
    "MODE_SAFE_CURRENT",
    "SATURATION_NONE",
    "SATURATION_AT_ZERO_CURRENT",
    "SATURATION_AT_MAX_CURRENT",
    "SATURATION_NO_AUTHORITY",
    "VehicleResult",
    "FloorComfort",
    "QuarterCarResult",
    "simulate_vehicle",
    "compare",
    "simulate_quarter_car",
    "stability",
    "rig_runs",
    "rig_grid",
    "sweep_runs",
    "run_sweep",
    "sweep_batches",
    "tune",
    "track",
    "suspension_presets",
]

__version__: Final[str]

SATURATION_NONE: Final[int]
SATURATION_AT_ZERO_CURRENT: Final[int]
SATURATION_AT_MAX_CURRENT: Final[int]
SATURATION_NO_AUTHORITY: Final[int]
MODE_FORCE_FEEDBACK: Final[int]
MODE_OBSERVER: Final[int]
MODE_OBSERVER_TAKEOVER: Final[int]
MODE_SAFE_CURRENT: Final[int]

@final
class DamperParams:
    """VEP damper parameters (thesis Table 4.2 in SI); omitted keywords keep the CRH3 defaults."""

    def __new__(
        cls,
        *,
        stiffness: Optional[float] = None,
        damping_passive: Optional[float] = None,
        damping_current_linear: Optional[float] = None,
        damping_current_quadratic: Optional[float] = None,
        damping_amplitude_gain: Optional[float] = None,
        damping_amplitude_decay: Optional[float] = None,
        yield_force_passive: Optional[float] = None,
        yield_force_per_current: Optional[float] = None,
        slope: Optional[float] = None,
        slope_decay: Optional[float] = None,
        force_offset: Optional[float] = None,
        current_max: Optional[float] = None,
    ) -> DamperParams: ...
    @property
    def stiffness(self) -> float:
        """Pre-yield (Maxwell spring) stiffness `k`, N/m."""
    @property
    def damping_passive(self) -> float:
        """Passive-off post-yield viscous damping `c0`, N·s/m."""
    @property
    def damping_current_linear(self) -> float:
        """Linear current coefficient of the viscous damping `ci1`, N·s/(m·A)."""
    @property
    def damping_current_quadratic(self) -> float:
        """Quadratic current coefficient of the viscous damping `ci2`, N·s/(m·A²)."""
    @property
    def damping_amplitude_gain(self) -> float:
        """Velocity-amplitude factor numerator `cv0`, dimensionless."""
    @property
    def damping_amplitude_decay(self) -> float:
        """Velocity-amplitude factor decay `cv1`, s/m."""
    @property
    def yield_force_passive(self) -> float:
        """Yield force at 0 A `d0`, N."""
    @property
    def yield_force_per_current(self) -> float:
        """Yield force per ampere `d1`, N/A."""
    @property
    def slope(self) -> float:
        """Pre-yield hysteresis slope at zero velocity amplitude `α0`, s/m."""
    @property
    def slope_decay(self) -> float:
        """Pre-yield slope decay with velocity amplitude `α1`, s/m."""
    @property
    def force_offset(self) -> float:
        """Force offset `f0` (accumulator pre-load), N."""
    @property
    def current_max(self) -> float:
        """Largest coil current `i_max`, A (the smallest is 0 A)."""
    def to_dict(self) -> dict[str, float]: ...
    @staticmethod
    def from_dict(values: Mapping[str, float]) -> DamperParams: ...
    @staticmethod
    def from_toml(text: str) -> DamperParams: ...
    def to_toml(self) -> str: ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Damper:
    """One damper with its own state, stepped sample by sample; starts relaxed."""

    def __new__(
        cls, params: Optional[DamperParams] = None, initial_displacement: float = 0.0
    ) -> Damper: ...
    def step(
        self, displacement: float, current: float, velocity_amplitude: float, dt: float
    ) -> float: ...
    def force_at(self, displacement: float) -> float: ...
    @property
    def internal_displacement(self) -> float:
        """Internal (evolutionary) displacement `y`, m."""
    @property
    def internal_velocity(self) -> float:
        """Internal velocity `ẏ` at the end of the last step, m/s."""
    @property
    def params(self) -> DamperParams: ...

@final
class HysteresisLoop:
    """Last cycle of a sinusoid test: arrays t (s), x (m), v (m/s), force (N) and a summary."""

    @property
    def t(self) -> _Float1d: ...
    @property
    def x(self) -> _Float1d: ...
    @property
    def v(self) -> _Float1d: ...
    @property
    def force(self) -> _Float1d: ...
    @property
    def force_max(self) -> float: ...
    @property
    def force_min(self) -> float: ...
    @property
    def dissipated_energy(self) -> float: ...

@final
class DamperModel:
    """A damper model of any kind (VEP, simple Bouc–Wen, Spencer) with its SI parameters."""

    @staticmethod
    def from_toml(text: str) -> DamperModel: ...
    @staticmethod
    def default(kind: str) -> DamperModel: ...
    def to_toml(self) -> str: ...
    @property
    def kind(self) -> str: ...
    def vep_params(self) -> Optional[DamperParams]: ...
    def parameters(self) -> dict[str, float]: ...

@final
class DamperFit:
    """Result of ``fit_damper``: the model, its report (dict), TOML and per-test signals."""

    @property
    def model(self) -> DamperModel: ...
    @property
    def params(self) -> Optional[DamperParams]: ...
    @property
    def report(self) -> dict[str, Any]: ...
    @property
    def toml(self) -> str: ...
    @property
    def tests(self) -> List[dict[str, Any]]: ...

def fit_damper(
    tests: Optional[List[Mapping[str, Any]]] = None,
    csv: Optional[List[str]] = None,
    model: str = "vep",
    fix: Optional[Mapping[str, float]] = None,
    max_step: float = 0.001,
    current_law: str = "both",
    columns: Optional[List[str]] = None,
    voltage_gain: Optional[float] = None,
    current: Optional[float] = None,
    smoothing: int = 0,
) -> DamperFit: ...
def simulate_damper(
    displacement: npt.ArrayLike,
    dt: float,
    current: _Real,
    velocity_amplitude: Optional[_Real] = None,
    params: Optional[Union[DamperParams, DamperModel]] = None,
) -> _Float1d: ...
def estimate_velocity_amplitude(displacement: npt.ArrayLike, dt: float) -> _Float1d: ...
def hysteresis_loop(
    frequency: float,
    amplitude: float,
    current: float,
    cycles: int = 5,
    dt: float = 0.0001,
    params: Optional[Union[DamperParams, DamperModel]] = None,
) -> HysteresisLoop: ...
def inverse_current(
    desired_force: _Real,
    internal_velocity: _Real,
    velocity_amplitude: _Real,
    params: Optional[DamperParams] = None,
) -> Tuple[_Float1d, npt.NDArray[np.uint8]]: ...
def passive_off_force(
    internal_velocity: _Real, velocity_amplitude: _Real, params: Optional[DamperParams] = None
) -> _Float1d: ...
def is_dissipative(force: _Real, relative_velocity: _Real) -> npt.NDArray[np.bool_]: ...
def velocity_amplitude(
    displacement: _Real, velocity: _Real, acceleration: _Real
) -> _Float1d: ...
def internal_state_from_force(
    displacement: _Real,
    velocity: _Real,
    force: _Real,
    force_rate: _Real,
    params: Optional[DamperParams] = None,
) -> Tuple[_Float1d, _Float1d]: ...

# --- ride comfort (crates/ride-comfort) ---------------------------------------------------------

@final
class ComfortIndex:
    """UIC 513 / EN 12299 N_MV of a 3-axis record (a_P95 in m/s²)."""

    @property
    def n_mv(self) -> float: ...
    @property
    def a_xp95(self) -> float: ...
    @property
    def a_yp95(self) -> float: ...
    @property
    def a_zp95(self) -> float: ...
    @property
    def windows(self) -> int: ...
    @property
    def rating(self) -> str: ...

@final
class LateralComfort:
    """Lateral comfort 6 a_YP95 (thesis eq 3.2), a_YP95 in m/s²."""

    @property
    def n_y(self) -> float: ...
    @property
    def a_yp95(self) -> float: ...
    @property
    def windows(self) -> int: ...
    @property
    def rating(self) -> str: ...

@final
class ContinuousComfort:
    """Continuous comfort C_c(t) (m/s²) at times t (s), with its max, mean and 95th percentile."""

    @property
    def values(self) -> _Float1d: ...
    @property
    def t(self) -> _Float1d: ...
    @property
    def max(self) -> float: ...
    @property
    def mean(self) -> float: ...
    @property
    def p95(self) -> float: ...

@final
class SperlingIndex:
    """Sperling ride index Wz."""

    @property
    def wz(self) -> float: ...
    @property
    def direction(self) -> str: ...
    @property
    def weighted_mean_square(self) -> float: ...
    @property
    def segments(self) -> int: ...
    @property
    def df(self) -> float: ...

def weight(a: npt.ArrayLike, fs: float, weighting: str = "Wd") -> _Float1d: ...
def weighting_magnitude(
    frequency: _Real, weighting: str = "Wd", fs: Optional[float] = None
) -> _Float1d: ...
def window_rms(a: npt.ArrayLike, fs: float, weighting: str = "Wd") -> _Float1d: ...
def n_mv(ax: npt.ArrayLike, ay: npt.ArrayLike, az: npt.ArrayLike, fs: float) -> ComfortIndex: ...
def lateral_comfort(ay: npt.ArrayLike, fs: float) -> LateralComfort: ...
def continuous_comfort(
    a: npt.ArrayLike, fs: float, weighting: str = "Wd"
) -> ContinuousComfort: ...
def sperling(a: npt.ArrayLike, fs: float, direction: str = "lateral") -> SperlingIndex: ...
def welch_psd(
    a: npt.ArrayLike, fs: float, segment_length: int
) -> Tuple[_Float1d, _Float1d]: ...
def sample_rate_from_time(t: npt.ArrayLike) -> float: ...

# --- semi-active control (crates/controller) ----------------------------------------------------

@final
class Command:
    """The command of one tick: current (A), forces (N), codes and the controller's estimates."""

    @property
    def current(self) -> float: ...
    @property
    def requested_current(self) -> float: ...
    @property
    def desired_force(self) -> float: ...
    @property
    def achieved_force(self) -> float: ...
    @property
    def clipped(self) -> bool: ...
    @property
    def saturation(self) -> int: ...
    @property
    def mode(self) -> int: ...
    @property
    def faulted(self) -> bool: ...
    @property
    def relative_velocity(self) -> float: ...
    @property
    def velocity_amplitude(self) -> float: ...
    @property
    def internal_velocity(self) -> float: ...

@final
class ControllerRun:
    """Per-tick arrays of a run (the fields of Command) and the damper force fed back (N)."""

    @property
    def current(self) -> _Float1d: ...
    @property
    def requested_current(self) -> _Float1d: ...
    @property
    def desired_force(self) -> _Float1d: ...
    @property
    def achieved_force(self) -> _Float1d: ...
    @property
    def clipped(self) -> npt.NDArray[np.bool_]: ...
    @property
    def saturation(self) -> npt.NDArray[np.uint8]: ...
    @property
    def mode(self) -> npt.NDArray[np.uint8]: ...
    @property
    def faulted(self) -> npt.NDArray[np.bool_]: ...
    @property
    def relative_velocity(self) -> _Float1d: ...
    @property
    def velocity_amplitude(self) -> _Float1d: ...
    @property
    def internal_velocity(self) -> _Float1d: ...
    @property
    def force(self) -> _Float1d: ...

@final
class Controller:
    """A semi-active controller for one MR damper (law + gains, inverse model, fail-safe)."""

    def __new__(cls) -> Controller: ...
    @staticmethod
    def passive_off(*, params: Optional[DamperParams] = None) -> Controller: ...
    @staticmethod
    def passive_on(
        *, current: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def viscous(
        *, damping: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def skyhook(
        *, damping: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def on_off_skyhook(
        *, on_current: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def groundhook(
        *, damping: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def nsv(
        *,
        stiffness: Optional[float] = None,
        damping: Optional[float] = None,
        params: Optional[DamperParams] = None,
    ) -> Controller: ...
    @staticmethod
    def nsf(
        *,
        stiffness: Optional[float] = None,
        friction: Optional[float] = None,
        params: Optional[DamperParams] = None,
    ) -> Controller: ...
    @staticmethod
    def add(
        *, on_current: Optional[float] = None, params: Optional[DamperParams] = None
    ) -> Controller: ...
    @staticmethod
    def from_toml(text: str) -> Controller: ...
    def to_toml(self) -> str: ...
    @property
    def law(self) -> str: ...
    @property
    def gains(self) -> dict[str, float]: ...
    @property
    def params(self) -> DamperParams: ...
    def reset(self) -> None: ...
    def tick(
        self,
        dt: float,
        displacement: Optional[float] = None,
        force: Optional[float] = None,
        body_velocity: Optional[float] = None,
        body_acceleration: Optional[float] = None,
        bogie_velocity: Optional[float] = None,
    ) -> Command: ...
    def run(
        self,
        dt: float,
        displacement: npt.ArrayLike,
        force: Optional[_Real] = None,
        body_velocity: Optional[_Real] = None,
        body_acceleration: Optional[_Real] = None,
        bogie_velocity: Optional[_Real] = None,
    ) -> ControllerRun: ...
    def run_damper(
        self,
        dt: float,
        displacement: npt.ArrayLike,
        body_velocity: Optional[_Real] = None,
        body_acceleration: Optional[_Real] = None,
        bogie_velocity: Optional[_Real] = None,
        velocity_amplitude: Optional[_Real] = None,
        params: Optional[DamperParams] = None,
    ) -> ControllerRun: ...

# --- vehicle simulators (crates/vehicle) ---------------------------------------------------------

# A suspension: a preset name, a dict/TOML of the `Suspension` schema, or a Controller.
_Suspension = Union[str, Mapping[str, Any], Controller]
# A track: a dict of the `TrackConfig` schema, or (distance, left, right) arrays in m.
_Track = Union[Mapping[str, Any], Tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike]]

@final
class FloorComfort:
    """Ride comfort at a floor point: N_y = 6 a_YP95 (a_YP95 in m/s²), UIC rating, Sperling Wz."""

    @property
    def point(self) -> str: ...
    @property
    def n_y(self) -> float: ...
    @property
    def a_yp95(self) -> float: ...
    @property
    def windows(self) -> int: ...
    @property
    def rating(self) -> str: ...
    @property
    def sperling_wz(self) -> float: ...

@final
class VehicleResult:
    """A 15-DOF run: columns as float64 arrays (SI units in `columns`), summary, configuration."""

    def __getitem__(self, name: str, /) -> _Float1d: ...
    def __contains__(self, name: str, /) -> bool: ...
    @property
    def columns(self) -> dict[str, str]: ...
    def keys(self) -> List[str]: ...
    @property
    def time(self) -> _Float1d: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def fs(self) -> float: ...
    @property
    def samples(self) -> int: ...
    @property
    def suspension(self) -> str: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def config(self) -> dict[str, Any]: ...
    def rms(self, name: str) -> float: ...
    def amplitude_spectrum(self, name: str) -> Tuple[_Float1d, _Float1d]: ...
    def comfort(self) -> Tuple[FloorComfort, FloorComfort]: ...
    def to_dict(self) -> dict[str, _Float1d]: ...
    def write_csv(self, path: Union[str, os.PathLike[str]]) -> None: ...
    def write_mcap(
        self, path: Union[str, os.PathLike[str]], prefix: Optional[str] = None
    ) -> int: ...

@final
class QuarterCarResult:
    """A quarter-car run: arrays (s, m, m/s, m/s², N, A) and steady-state maxima."""

    @property
    def time(self) -> _Float1d: ...
    @property
    def sprung_displacement(self) -> _Float1d: ...
    @property
    def sprung_acceleration(self) -> _Float1d: ...
    @property
    def relative_displacement(self) -> _Float1d: ...
    @property
    def relative_velocity(self) -> _Float1d: ...
    @property
    def force(self) -> _Float1d: ...
    @property
    def desired_force(self) -> _Float1d: ...
    @property
    def current(self) -> _Float1d: ...
    @property
    def max_displacement(self) -> float: ...
    @property
    def max_acceleration(self) -> float: ...
    @property
    def law(self) -> str: ...
    @property
    def config(self) -> dict[str, Any]: ...
    def to_dict(self) -> dict[str, _Float1d]: ...

def simulate_vehicle(
    suspension: Optional[_Suspension] = None,
    *,
    speed_kmh: Optional[float] = None,
    speed_m_s: Optional[float] = None,
    duration_s: Optional[float] = None,
    dt_s: Optional[float] = None,
    seed: Optional[int] = None,
    spectrum: Optional[str] = None,
    track: Optional[_Track] = None,
    config: Optional[_Config] = None,
) -> VehicleResult: ...
def compare(
    suspensions: Optional[Iterable[_Suspension]] = None,
    seeds: Optional[Iterable[int]] = None,
    *,
    speed_kmh: Optional[float] = None,
    speed_m_s: Optional[float] = None,
    duration_s: Optional[float] = None,
    dt_s: Optional[float] = None,
    spectrum: Optional[str] = None,
    track: Optional[_Track] = None,
    config: Optional[_Config] = None,
    threads: Optional[int] = None,
    progress: bool = True,
) -> List[dict[str, Any]]: ...
def simulate_quarter_car(
    law: Optional[_Suspension] = None, config: Optional[_Config] = None, **overrides: Any
) -> QuarterCarResult: ...
def suspension_presets() -> List[str]: ...
def track(
    *,
    speed_kmh: Optional[float] = None,
    speed_m_s: Optional[float] = None,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    spectrum: Optional[str] = None,
    config: Optional[_Config] = None,
    step: float = 0.1,
) -> Dict[str, _Float1d]: ...
def stability(
    speeds_kmh: Sequence[float],
    suspension: str = "passive",
    current: float = 1.0,
    velocity_amplitude: float = 0.02,
    vehicle: str = "thesis",
    modes: int = 3,
) -> Dict[str, Any]: ...
def rig_runs(
    speeds_kmh: Sequence[float],
    currents: Sequence[float],
    *,
    spectrum: Optional[str] = None,
    duration_s: float = 30.0,
    vehicle: str = "thesis",
    force_scale: float = 1.0,
) -> List[str]: ...
def rig_grid(
    speeds_kmh: Sequence[float],
    currents: Sequence[float],
    rows: Sequence[Dict[str, Any]],
) -> Dict[str, Any]: ...
def sweep_runs(description: Optional[_Config] = None) -> List[str]: ...
def run_sweep(
    runs: Sequence[str],
    *,
    threads: Optional[int] = None,
    progress: Optional[Callable[[], object]] = None,
) -> List[Dict[str, Any]]: ...
def sweep_batches(runs: Sequence[str], batch_size: int) -> List[List[int]]: ...
def tune(
    law: str,
    *,
    objective: str = "nmv",
    actuation: str = "mr",
    speeds_kmh: Optional[Sequence[float]] = None,
    seeds: Optional[Sequence[int]] = None,
    max_force_n: Optional[float] = None,
    max_stroke_m: Optional[float] = None,
    duration_s: float = 30.0,
    max_iterations: int = 40,
    pareto_points: int = 5,
    config: Optional[_Config] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[str, int], object]] = None,
) -> Dict[str, Any]: ...
