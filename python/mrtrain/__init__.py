"""mrtrain — semi-active MR-damper suspensions for high-speed trains (Rust core, NumPy API).

The damper model of the thesis (current-frequency-amplitude dependent viscoelastic-plastic
model, Table 4.2 parameters for the CRH3 type-C damper), its inverse and the semi-active
helpers; the semi-active controller with every control law (``Controller``); ride comfort
(ISO 2631-1 / EN 12299 Wd and Wb weightings, UIC 513 N_MV, continuous comfort, Sperling Wz);
the vehicle simulators in closed loop: the quarter car of thesis §5.2 (``simulate_quarter_car``)
and the CRH3 15-DOF lateral vehicle (``simulate_vehicle``, batches with ``compare``); sweeps of
many runs as a pandas table on local threads or a Dask cluster (``sweep``) and gain tuning with
its Pareto fronts (``tune``, ``pareto_figure``).
Every quantity is in SI units (m, m/s, m/s², N, A, s, Hz, J). Array functions take
NumPy arrays or sequences of real numbers, return float64 arrays, release the GIL while they
run and raise ``ValueError``/``TypeError`` naming the offending argument.

``python -m mrtrain.validate [--out DIR] [--quick]`` regenerates the thesis comparisons
(figures and a Markdown report; needs matplotlib, the ``validate`` extra).
"""

from enum import IntEnum

from . import _native
from ._native import (
    ComfortIndex,
    Command,
    ContinuousComfort,
    Controller,
    ControllerRun,
    Damper,
    DamperFit,
    DamperModel,
    DamperParams,
    FloorComfort,
    HysteresisLoop,
    LateralComfort,
    QuarterCarResult,
    SperlingIndex,
    VehicleResult,
    compare,
    continuous_comfort,
    estimate_velocity_amplitude,
    fit_damper,
    hysteresis_loop,
    internal_state_from_force,
    inverse_current,
    is_dissipative,
    lateral_comfort,
    n_mv,
    passive_off_force,
    sample_rate_from_time,
    simulate_damper,
    simulate_quarter_car,
    simulate_vehicle,
    sperling,
    suspension_presets,
    stability,
    rig_grid,
    rig_runs,
    run_sweep,
    sweep_batches,
    sweep_runs,
    track,
    velocity_amplitude,
    weight,
    weighting_magnitude,
    welch_psd,
    window_rms,
)

from .identify import plot_fit
from .sweeps import rig, sweep
from .tuning import TuneResult, pareto_figure, tune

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


class DamperMode(IntEnum):
    """How the controller controlled a damper in a tick (``Command.mode``, ``ControllerRun.mode``)."""

    #: Normal control, internal state from the force sensor.
    FORCE_FEEDBACK = _native.MODE_FORCE_FEEDBACK
    #: Normal control, internal state from the model-based observer (no force sensor configured).
    OBSERVER = _native.MODE_OBSERVER
    #: The force signal is faulted; the observer took over.
    OBSERVER_TAKEOVER = _native.MODE_OBSERVER_TAKEOVER
    #: A needed signal (or dt) is faulted: the safe current is applied.
    SAFE_CURRENT = _native.MODE_SAFE_CURRENT


__all__ = [
    "ComfortIndex",
    "Command",
    "ContinuousComfort",
    "Controller",
    "ControllerRun",
    "Damper",
    "DamperFit",
    "DamperMode",
    "DamperModel",
    "DamperParams",
    "FloorComfort",
    "HysteresisLoop",
    "LateralComfort",
    "QuarterCarResult",
    "Saturation",
    "SperlingIndex",
    "TuneResult",
    "VehicleResult",
    "compare",
    "continuous_comfort",
    "estimate_velocity_amplitude",
    "fit_damper",
    "hysteresis_loop",
    "internal_state_from_force",
    "inverse_current",
    "is_dissipative",
    "lateral_comfort",
    "n_mv",
    "pareto_figure",
    "passive_off_force",
    "plot_fit",
    "sample_rate_from_time",
    "simulate_damper",
    "simulate_quarter_car",
    "simulate_vehicle",
    "sperling",
    "suspension_presets",
    "stability",
    "rig",
    "rig_grid",
    "rig_runs",
    "run_sweep",
    "sweep",
    "sweep_batches",
    "sweep_runs",
    "track",
    "tune",
    "velocity_amplitude",
    "weight",
    "weighting_magnitude",
    "welch_psd",
    "window_rms",
]
