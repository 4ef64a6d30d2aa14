# Type stubs of the Rust extension `mrtrain._native` (crates/pybind), written by hand and
# checked against the runtime signatures by python/tests/test_stubs.py. SI units throughout.
from typing import Final, Mapping, Optional, Sequence, SupportsFloat, Tuple, Union

import numpy as np
import numpy.typing as npt

# A real-valued argument: a number, or a 1-d array/sequence of numbers (float, int or bool).
_Real = Union[SupportsFloat, npt.ArrayLike]
_Float1d = npt.NDArray[np.float64]

__version__: Final[str]

SATURATION_NONE: Final[int]
SATURATION_AT_ZERO_CURRENT: Final[int]
SATURATION_AT_MAX_CURRENT: Final[int]
SATURATION_NO_AUTHORITY: Final[int]

class DamperParams:
    """VEP damper parameters (thesis Table 4.2 in SI); omitted keywords keep the CRH3 defaults."""

    def __init__(
        self,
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
    ) -> None: ...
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
    def __eq__(self, other: object) -> bool: ...

class Damper:
    """One damper with its own state, stepped sample by sample; starts relaxed."""

    def __init__(
        self, params: Optional[DamperParams] = None, initial_displacement: float = 0.0
    ) -> None: ...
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

def simulate_damper(
    displacement: Union[npt.ArrayLike, Sequence[float]],
    dt: float,
    current: _Real,
    velocity_amplitude: Optional[_Real] = None,
    params: Optional[DamperParams] = None,
) -> _Float1d: ...
def estimate_velocity_amplitude(
    displacement: Union[npt.ArrayLike, Sequence[float]], dt: float
) -> _Float1d: ...
def hysteresis_loop(
    frequency: float,
    amplitude: float,
    current: float,
    cycles: int = 5,
    dt: float = 0.0001,
    params: Optional[DamperParams] = None,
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
