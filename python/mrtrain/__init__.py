"""mrtrain — semi-active MR-damper suspensions for high-speed trains (Rust core, NumPy API).

The damper model of the thesis (current-frequency-amplitude dependent viscoelastic-plastic
model, Table 4.2 parameters for the CRH3 type-C damper), its inverse and the semi-active
helpers. Every quantity is in SI units (m, m/s, m/s², N, A, s, Hz, J). Array functions take
NumPy arrays or sequences of real numbers, return float64 arrays, release the GIL while they
run and raise ``ValueError``/``TypeError`` naming the offending argument.

Modules still to come slot in beside this one: ``mrtrain.validate`` (thesis figures).
"""

from enum import IntEnum

from . import _native
from ._native import (
    Damper,
    DamperParams,
    HysteresisLoop,
    estimate_velocity_amplitude,
    hysteresis_loop,
    internal_state_from_force,
    inverse_current,
    is_dissipative,
    passive_off_force,
    simulate_damper,
    velocity_amplitude,
)

__version__: str = _native.__version__


class Saturation(IntEnum):
    """How a commanded current relates to the desired force (codes of ``inverse_current``)."""

    #: The desired force is achievable and realised exactly (in the model).
    NONE = _native.SATURATION_NONE
    #: The desired force lies beyond the passive-off force: 0 A, the nearest achievable force.
    AT_ZERO_CURRENT = _native.SATURATION_AT_ZERO_CURRENT
    #: The desired force lies beyond the force at ``current_max``: ``current_max``.
    AT_MAX_CURRENT = _native.SATURATION_AT_MAX_CURRENT
    #: The internal velocity is 0: the current has no influence on the force; 0 A.
    NO_AUTHORITY = _native.SATURATION_NO_AUTHORITY


__all__ = [
    "Damper",
    "DamperParams",
    "HysteresisLoop",
    "Saturation",
    "estimate_velocity_amplitude",
    "hysteresis_loop",
    "internal_state_from_force",
    "inverse_current",
    "is_dissipative",
    "passive_off_force",
    "simulate_damper",
    "velocity_amplitude",
]
