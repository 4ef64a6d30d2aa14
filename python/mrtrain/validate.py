"""Regenerate the thesis comparisons: ``python -m mrtrain.validate [--out DIR] [--quick]``.

Writes PNG figures and a Markdown report ``report.md`` into DIR (default ``mrtrain-validate``):

* damper hysteresis loops of the VEP model (force–displacement and force–velocity): current
  dependence at 3 Hz / 4 mm (thesis Figs 4.6, 4.7), amplitude dependence at 3 Hz / 0.8 A
  (Figs 4.8, 4.9), frequency dependence at 4 mm / 0.8 A (Figs 4.10, 4.11) and the equal
  velocity-amplitude pairs (Figs 4.12, 4.13);
* the quarter car (docs/physics.md §4, thesis §5.2, Figs 5.3–5.13): sprung-mass responses and damper loops
  per law, and the table of steady-state reductions against the passive damper beside the
  thesis's numbers;
* the CRH3 15-DOF vehicle (thesis §5.3): Table 5.5 / 5.6 layout over several track seeds with
  ratios to passive beside the thesis's ratios, and car-body acceleration amplitude spectra
  (Fig 5.19);
* ride comfort ``N_y = 6·a_YP95`` at the floor points against running speed for passive,
  clipped NSV and NSF;
* running stability with the creep contact (docs/physics.md §9): the least-damped mode's damping
  ratio against speed and the root locus of the linearised 15-DOF, and the roller-rig grid of
  thesis chapter 3 (passive-on currents × speeds) as a heat map of ``N_y`` with the best current
  per speed beside the thesis's.

``--quick`` runs short simulations (6 s, 2 seeds, 3 speeds; a coarse stability sweep and a
2 × 3 rig grid of 6 s cells) so that CI finishes in well under a minute; the default settings
use the thesis's 30 s runs and its 8 × 6 rig grid. Needs matplotlib (the ``validate``
extra: ``pip install 'mrtrain[validate]'``); figures are drawn with the Agg backend.
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import statistics
import sys
import textwrap
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _native as native
from .sweeps import rig

# Thesis Table 5.5 (car body RMS) and Table 5.6 (leading truck RMS): System A passive,
# B clipped NSV, C NSF. Lateral m/s², yaw rad/s², roll rad/s².
THESIS_BODY = {
    "passive": {"lateral": 0.1450, "yaw": 0.0344, "roll": 7.4148e-5},
    "clipped-nsv": {"lateral": 0.0740, "yaw": 0.0177, "roll": 1.1060e-4},
    "nsf": {"lateral": 0.0751, "yaw": 0.0180, "roll": 1.2597e-4},
}
THESIS_TRUCK = {
    "passive": {"lateral": 8.3311, "yaw": 2.1157},
    "clipped-nsv": {"lateral": 8.8591, "yaw": 6.6616},
    "nsf": {"lateral": 8.9024, "yaw": 6.6616},
}
VEHICLE_SUSPENSIONS = ["passive", "passive-off", "clipped-nsv", "nsf"]
COMFORT_SUSPENSIONS = ["passive", "clipped-nsv", "nsf"]
LABELS = {
    "passive": "passive hydraulic (System A)",
    "passive-off": "MR passive-off (0 A)",
    "clipped-nsv": "clipped NSV −15 kN/m, 10 kN·s/m (System B)",
    "nsf": "NSF −15 kN/m, 500 N (System C)",
}

# docs/physics.md §4 / thesis §5.2: (preset, description, thesis displacement / acceleration reduction %,
# thesis figures).
QUARTER_CAR_LAWS: List[Tuple[str, str, str, str]] = [
    ("active-skyhook", "skyhook 50 kN·s/m (ideal)", "25 / 26", "5.3, 5.4"),
    ("active-nsv", "NSV −140 kN/m, 18 kN·s/m (ideal)", "≈ skyhook", "5.5, 5.6"),
    ("active-nsv-300", "NSV −300 kN/m, 18 kN·s/m (ideal)", "52 / 52", "5.7, 5.8"),
    ("clipped-nsv", "clipped NSV −140 kN/m, 18 kN·s/m (MR)", "28 / 17", "5.9"),
    ("nsf", "NSF −140 kN/m, 1.8 kN (MR)", "32 / 17", "5.12, 5.13"),
    ("active-nsf", "NSF −140 kN/m, 1.8 kN (ideal)", "—", "—"),
    ("skyhook", "clipped skyhook 50 kN·s/m (MR)", "—", "—"),
    ("passive-off", "MR passive-off (0 A)", "—", "—"),
]
DAMPER_PARAMETERS = "VEP model, thesis Table 4.2 (CRH3 type-C damper)"


@dataclasses.dataclass(frozen=True)
class Settings:
    """How much to simulate."""

    #: Length of each 15-DOF run, s.
    duration_s: float
    #: Track seeds of the Table 5.5 comparison.
    seeds: Tuple[int, ...]
    #: Running speeds of the comfort sweep, km/h.
    speeds_kmh: Tuple[float, ...]
    #: Track seeds of the comfort sweep.
    comfort_seeds: Tuple[int, ...]
    #: Length of each run of the comfort sweep, s (a 5 s window per N_y sample).
    comfort_duration_s: float
    #: Speeds of the linear stability sweep, km/h.
    stability_speeds_kmh: Tuple[float, ...]
    #: Speeds of the roller-rig grid, km/h.
    rig_speeds_kmh: Tuple[float, ...]
    #: Currents of the roller-rig grid, A.
    rig_currents_a: Tuple[float, ...]
    #: Length of each rig cell's run, s.
    rig_duration_s: float
    #: Running speed of the Table 5.5 comparison, km/h.
    speed_kmh: float = 300.0

    @staticmethod
    def full() -> "Settings":
        """The thesis's 30 s runs over 10 seeds; 60 s runs (12 windows) for the comfort sweep;
        stability every 5 km/h; the thesis's rig grid (8 speeds × 6 currents, 30 s cells)."""
        speeds = (200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0)
        return Settings(30.0, tuple(range(1, 11)), speeds, (1, 2, 3), 60.0,
                        tuple(float(v) for v in range(50, 401, 5)),
                        (80.0, 120.0, 160.0, 200.0, 250.0, 280.0, 320.0, 350.0),
                        (0.0, 0.4, 0.8, 1.2, 1.6, 2.0), 30.0)

    @staticmethod
    def quick() -> "Settings":
        """Short runs for CI."""
        return Settings(6.0, (1, 2), (200.0, 275.0, 350.0), (1,), 6.0,
                        tuple(float(v) for v in range(50, 401, 25)), (160.0, 350.0),
                        (0.0, 0.8, 2.0), 6.0)


def _suptitle(figure: Any, text: str, width: int, fontsize: float = 9) -> None:
    """A figure title wrapped to `width` characters per line."""
    lines = [textwrap.fill(line, width) for line in text.split("\n")]
    figure.suptitle("\n".join(lines), fontsize=fontsize)


def _pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (imported on first use: an optional dependency)."""
    try:
        import matplotlib
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise SystemExit(
            "mrtrain.validate needs matplotlib: pip install 'mrtrain[validate]'"
        ) from error
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


class Report:
    """Collects Markdown and writes figures into the output directory."""

    def __init__(self, out: pathlib.Path) -> None:
        self.out = out
        self.lines: List[str] = []
        self.figures: List[str] = []
        self.plt = _pyplot()

    def add(self, *lines: str) -> None:
        self.lines.extend(lines)

    def table(self, header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for row in rows:
            self.lines.append("| " + " | ".join(row) + " |")
        self.lines.append("")

    def save(self, figure: Any, name: str, caption: str) -> None:
        path = self.out / f"{name}.png"
        figure.savefig(path, dpi=110)
        self.plt.close(figure)
        self.figures.append(path.name)
        self.lines.extend([f"![{caption}]({path.name})", "", f"*{caption}*", ""])

    def write(self) -> pathlib.Path:
        path = self.out / "report.md"
        path.write_text("\n".join(self.lines) + "\n", encoding="utf-8")
        return path


# --- damper ---------------------------------------------------------------------------------------


def _loops(report: Report, cases: Sequence[Tuple[str, float, float, float]], name: str,
           title: str, caption: str) -> List[List[str]]:
    """One figure of loops (force–displacement left, force–velocity right) for the `cases`
    (label, frequency Hz, amplitude m, current A); returns the summary rows."""
    figure, (left, right) = report.plt.subplots(1, 2, figsize=(11, 4.4))
    rows: List[List[str]] = []
    for label, frequency, amplitude, current in cases:
        loop = native.hysteresis_loop(frequency, amplitude, current)
        left.plot(loop.x * 1e3, loop.force / 1e3, label=label)
        right.plot(loop.v, loop.force / 1e3, label=label)
        rows.append([
            f"{frequency:g}", f"{amplitude * 1e3:g}", f"{current:g}",
            f"{2 * np.pi * frequency * amplitude:.4f}", f"{loop.force_max / 1e3:.3f}",
            f"{loop.force_min / 1e3:.3f}", f"{loop.dissipated_energy:.2f}",
        ])
    left.set(xlabel="displacement x (mm)", ylabel="damper force F (kN)", title="force–displacement")
    right.set(xlabel="velocity ẋ (m/s)", ylabel="damper force F (kN)", title="force–velocity")
    for axes in (left, right):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    _suptitle(figure, f"{title}\n{DAMPER_PARAMETERS}; steady cycle (5th of 5), dt = 0.1 ms",
              120, 10)
    figure.tight_layout()
    report.save(figure, name, caption)
    return rows


def damper_section(report: Report) -> None:
    report.add("## 1. MR damper hysteresis (thesis §4.3, Figs 4.6–4.13)", "",
               f"{DAMPER_PARAMETERS}; sinusoidal displacement `x = A sin 2πft` from rest at "
               "constant current, velocity amplitude `vm = 2πfA`; the fifth cycle is shown.", "")
    rows: List[List[str]] = []
    currents = [0.0, 0.4, 0.8, 1.0, 1.6, 2.0]
    rows += _loops(report, [(f"{i:g} A", 3.0, 4e-3, i) for i in currents], "damper_current",
                   "Current dependence: f = 3 Hz, A = 4 mm, i = 0 … 2 A",
                   "Current dependence at 3 Hz, 4 mm (thesis Figs 4.6, 4.7)")
    rows += _loops(report, [(f"{a:g} mm", 3.0, a * 1e-3, 0.8) for a in (2, 4, 6)],
                   "damper_amplitude", "Amplitude dependence: f = 3 Hz, i = 0.8 A",
                   "Amplitude dependence at 3 Hz, 0.8 A (thesis Figs 4.8, 4.9)")
    rows += _loops(report, [(f"{f:g} Hz", f, 4e-3, 0.8) for f in (1, 3, 5)], "damper_frequency",
                   "Frequency dependence: A = 4 mm, i = 0.8 A",
                   "Frequency dependence at 4 mm, 0.8 A (thesis Figs 4.10, 4.11)")
    rows += _loops(report, [
        ("2 Hz, 4 mm, 0.8 A", 2.0, 4e-3, 0.8), ("4 Hz, 2 mm, 0.8 A", 4.0, 2e-3, 0.8),
        ("2 Hz, 6 mm, 0.6 A", 2.0, 6e-3, 0.6), ("3 Hz, 4 mm, 0.6 A", 3.0, 4e-3, 0.6),
    ], "damper_equal_vm", "Equal velocity amplitude pairs (vm = 50.3 mm/s; 75.4 mm/s)",
        "Equal velocity-amplitude scenarios (thesis Figs 4.12, 4.13): the force–velocity loops "
        "of each pair coincide")
    report.add("Loop summary (peak forces and energy dissipated per cycle `∮ F dx`):", "")
    report.table(["f (Hz)", "A (mm)", "i (A)", "vm (m/s)", "F max (kN)", "F min (kN)",
                  "energy (J)"], rows)
    report.add("Fig 4.13's pair follows its caption (3 Hz / 4 mm, equal `vm` with 2 Hz / 6 mm); "
               "the thesis text's \"3 Hz, 6 mm\" would not share the velocity amplitude.", "")


# --- quarter car ----------------------------------------------------------------------------------


def _modal_figure(report: Report, plant: Dict[str, float]) -> None:
    """Thesis Figs 5.10, 5.11: natural frequencies of the undamped quarter car with the emulated
    stiffness `k` added to `k_s` (eqs 5.19, 5.20), and the damping ratio of the sprung-mass mode
    with `c_nsv` = 18 kN·s/m (the eigenvalues of eq 5.13's state matrix), against `k`."""
    m = np.diag([plant["sprung_mass"], plant["unsprung_mass"]])
    k_s, k_p, c_p = plant["suspension_stiffness"], plant["primary_stiffness"], plant["primary_damping"]
    stiffness = np.linspace(-0.9 * k_s, 0.6 * k_s, 301)
    low, high, zeta = [], [], []
    for k in stiffness:
        kk = np.array([[k_s + k, -(k_s + k)], [-(k_s + k), k_s + k + k_p]])
        omega_squared = np.sort(np.linalg.eigvals(np.linalg.solve(m, kk)).real)
        low.append(np.sqrt(omega_squared[0]) / (2 * np.pi))
        high.append(np.sqrt(omega_squared[1]) / (2 * np.pi))
        c = np.array([[18e3, -18e3], [-18e3, 18e3 + c_p]])
        state = np.block([[np.zeros((2, 2)), np.eye(2)],
                          [-np.linalg.solve(m, kk), -np.linalg.solve(m, c)]])
        eigenvalues = np.linalg.eigvals(state)
        pair = eigenvalues[eigenvalues.imag > 0]
        sprung = pair[np.argmin(np.abs(pair))] if pair.size == 2 else np.nan
        zeta.append(float(-sprung.real / abs(sprung)) if pair.size == 2 else np.nan)
    figure, (left, right) = report.plt.subplots(1, 2, figsize=(11, 4))
    left.plot(stiffness / 1e3, low, label="sprung-mass mode")
    left.plot(stiffness / 1e3, high, label="unsprung-mass mode")
    left.set(xlabel="emulated stiffness k (kN/m)", ylabel="natural frequency (Hz)",
             title="undamped natural frequencies (eqs 5.19–5.25)")
    right.plot(stiffness / 1e3, zeta)
    right.set(xlabel="emulated stiffness k (kN/m)", ylabel="damping ratio ζ (–)",
              title="sprung-mass mode, c = 18 kN·s/m")
    for ax in (left, right):
        for k in (-140.0, -300.0):
            ax.axvline(k, color="grey", lw=0.8, ls=":")
        ax.grid(True, alpha=0.3)
    left.legend(fontsize=8)
    _suptitle(figure, "Quarter car with emulated stiffness k added to k_s (thesis Figs 5.10, "
              f"5.11); Table 5.1 plant; dotted: k = −140 and −300 kN/m", 130)
    figure.tight_layout()
    report.save(figure, "quarter_car_modal", "Natural frequencies and sprung-mode damping "
                "ratio against the emulated stiffness (thesis Figs 5.10, 5.11)")
    at_zero = (float(np.interp(0.0, stiffness, low)), float(np.interp(0.0, stiffness, high)))
    report.add("Eqs 5.21 and 5.22 of the thesis label the roots the other way round: the `+` root "
               f"is the unsprung-mass mode ({at_zero[1]:.2f} Hz at k = 0), the `−` root the "
               f"sprung-mass mode ({at_zero[0]:.2f} Hz); the figure uses the eigenvalues.", "")


def quarter_car_section(report: Report) -> None:
    passive = native.simulate_quarter_car("passive")
    config = passive.config
    plant = config["plant"]
    parameters = (
        f"Table 5.1: m_s = {plant['sprung_mass']:g} kg, k_s = {plant['suspension_stiffness']:g} "
        f"N/m, c_s = {plant['passive_damping']:g} N·s/m, m_u = {plant['unsprung_mass']:g} kg, "
        f"k_p = {plant['primary_stiffness']:g} N/m, c_p = {plant['primary_damping']:g} N·s/m; "
        f"track {config['track_amplitude_m'] * 1e3:g} mm at {config['track_frequency_hz']:g} Hz, "
        f"{config['duration_s']:g} s, dt = {config['dt_s'] * 1e3:g} ms"
    )
    report.add("## 2. Quarter car (docs/physics.md §4, thesis §5.2, Figs 5.3–5.13)", "", parameters + ".",
               "", f"Steady-state maxima over the last {config['steady_window_s']:g} s; reductions "
               "`1 − max(law)/max(passive)` of |x_s| (about the static equilibrium) and |ẍ_s|. "
               "'ideal' rows realise the law's force exactly; 'MR' rows run the MR damper model "
               "with the controller (clipping to dissipative forces, inverse model).", "")
    rows: List[List[str]] = [[
        "passive 10 kN·s/m", "passive", f"{passive.max_displacement * 1e3:.3f}",
        f"{passive.max_acceleration:.3f}", "0 / 0", "0 / 0", "—",
    ]]
    window = passive.time >= passive.time[-1] - config["steady_window_s"]
    shown = passive.time >= passive.time[-1] - 3.0
    ideal: List[Tuple[float, float]] = []  # (ours, thesis) reductions of the ideal rows, %
    for preset, description, thesis, figures in QUARTER_CAR_LAWS:
        result = native.simulate_quarter_car(preset)
        displacement = 100 * (1 - result.max_displacement / passive.max_displacement)
        acceleration = 100 * (1 - result.max_acceleration / passive.max_acceleration)
        if preset.startswith("active-") and "/" in thesis:
            numbers = [float(v) for v in thesis.split("/")]
            ideal += [(displacement, numbers[0]), (acceleration, numbers[1])]
        rows.append([description, f"`{preset}`", f"{result.max_displacement * 1e3:.3f}",
                     f"{result.max_acceleration:.3f}", f"{displacement:.1f} / {acceleration:.1f}",
                     thesis, figures])
        if figures == "—":
            continue
        figure, axes = report.plt.subplots(2, 2, figsize=(11, 7))
        for run, style, label in ((passive, "--", "passive"), (result, "-", preset)):
            axes[0, 0].plot(run.time[shown], run.sprung_displacement[shown] * 1e3, style,
                            label=label)
            axes[0, 1].plot(run.time[shown], run.sprung_acceleration[shown], style, label=label)
            axes[1, 0].plot(run.relative_displacement[window] * 1e3, run.force[window] / 1e3,
                            style, label=label)
            axes[1, 1].plot(run.relative_velocity[window], run.force[window] / 1e3, style,
                            label=label)
        if preset in ("clipped-nsv", "nsf"):
            axes[1, 0].plot(result.relative_displacement[window] * 1e3,
                            result.desired_force[window] / 1e3, ":", label="desired (unclipped)")
            axes[1, 1].plot(result.relative_velocity[window], result.desired_force[window] / 1e3,
                            ":", label="desired (unclipped)")
        axes[0, 0].set(xlabel="time t (s)", ylabel="sprung displacement x_s (mm)")
        axes[0, 1].set(xlabel="time t (s)", ylabel="sprung acceleration ẍ_s (m/s²)")
        axes[1, 0].set(xlabel="damper displacement x_s − x_u (mm)", ylabel="force F (kN)")
        axes[1, 1].set(xlabel="damper velocity ẋ_s − ẋ_u (m/s)", ylabel="force F (kN)")
        for ax in axes.flat:
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        _suptitle(figure, f"Quarter car, {description}: reduction {displacement:.1f} % / "
                  f"{acceleration:.1f} % (thesis {thesis})\n{parameters}", 130)
        figure.tight_layout()
        report.save(figure, f"quarter_car_{preset}",
                    f"Quarter car, {description} against passive (thesis Figs {figures})")
    _modal_figure(report, plant)
    report.add("### docs/physics.md §4 table", "")
    report.table(["law", "preset", "max abs(x_s) (mm)", "max abs(ẍ_s) (m/s²)",
                  "ours: disp / acc reduction (%)", "thesis (%)", "thesis figs"], rows)
    deviation = max(abs(value - thesis) for value, thesis in ideal)
    report.add(f"The ideal rows with thesis numbers (skyhook, NSV −300) differ from them by at "
               f"most {deviation:.1f} percentage points (docs/physics.md §4 asks for ±5). The MR rows depend "
               "on the damper model's passive-off (0 A) force, the floor the clipped laws cannot "
               "go below; they are what the model gives, beside the thesis's numbers.", "")


# --- 15-DOF vehicle -------------------------------------------------------------------------------


def _mean_sd(values: Sequence[float]) -> Tuple[float, float]:
    mean = statistics.fmean(values)
    return mean, (statistics.stdev(values) if len(values) > 1 else 0.0)


def _fmt(values: Sequence[float], digits: str = ".4f") -> str:
    mean, sd = _mean_sd(values)
    return f"{mean:{digits}} ± {sd:{digits}}" if len(values) > 1 else f"{mean:{digits}}"


def vehicle_section(report: Report, settings: Settings) -> None:
    seeds = list(settings.seeds)
    run_options: Dict[str, Any] = {"duration_s": settings.duration_s,
                                   "speed_kmh": settings.speed_kmh}
    parameters = (f"CRH3 15-DOF (Tables 5.3, 5.4), {settings.speed_kmh:g} km/h, German "
                  f"low-interference random track (2–200 m), {settings.duration_s:g} s, RK4 1 ms, "
                  f"controller 1 kHz, seeds {seeds[0]}–{seeds[-1]}")
    started = time.perf_counter()
    runs = native.compare(VEHICLE_SUSPENSIONS, seeds=seeds, **run_options)
    wall = time.perf_counter() - started
    by: Dict[str, List[Dict[str, Any]]] = {name: [] for name in VEHICLE_SUSPENSIONS}
    for entry in runs:
        by[entry["suspension"]].append(entry["summary"])
    report.add("## 3. CRH3 15-DOF vehicle (thesis §5.3, Tables 5.5, 5.6, Fig 5.19)", "",
               parameters + f"; {len(runs)} runs in {wall:.1f} s (`mrtrain.compare`).", "",
               "The thesis's track was measured and is unpublished, so absolute RMS values are "
               "not comparable; the ratios to passive are. Values are mean ± standard deviation "
               "over the seeds; a ratio is taken per seed, then averaged.", "")

    def ratio(name: str, key: str, index: Optional[int] = None) -> List[float]:
        def get(summary: Dict[str, Any]) -> float:
            value = summary[key]
            return float(value if index is None else value[index])
        return [get(s) / get(p) for s, p in zip(by[name], by["passive"])]

    def values(name: str, key: str, index: Optional[int] = None) -> List[float]:
        return [float(s[key] if index is None else s[key][index]) for s in by[name]]

    body_rows: List[List[str]] = []
    for name in VEHICLE_SUSPENSIONS:
        reference = THESIS_BODY.get(name)
        cells = [LABELS[name]]
        for key, axis in (("body_lateral_rms", "lateral"), ("body_yaw_rms", "yaw")):
            cells += [_fmt(values(name, key)), _fmt(ratio(name, key), ".3f"),
                    f"{reference[axis]:.4f}" if reference else "—",
                    f"{reference[axis] / THESIS_BODY['passive'][axis]:.3f}" if reference else "—"]
        cells += [_fmt(values(name, "body_roll_rms"), ".2e")]
        body_rows.append(cells)
    report.add("### Car body, RMS acceleration (Table 5.5 layout)", "")
    report.table(["suspension", "lateral (m/s²)", "ratio", "thesis", "thesis ratio",
                  "yaw (rad/s²)", "ratio", "thesis", "thesis ratio", "roll (rad/s²)"], body_rows)
    truck_rows: List[List[str]] = []
    for name in VEHICLE_SUSPENSIONS:
        reference = THESIS_TRUCK.get(name)
        cells = [LABELS[name]]
        for key, axis in (("truck_lateral_rms", "lateral"), ("truck_yaw_rms", "yaw")):
            cells += [_fmt(values(name, key, 0), ".3f"), _fmt(ratio(name, key, 0), ".3f"),
                    f"{reference[axis]:.4f}" if reference else "—",
                    f"{reference[axis] / THESIS_TRUCK['passive'][axis]:.3f}" if reference else "—"]
        truck_rows.append(cells)
    report.add("### Leading truck, RMS acceleration (Table 5.6 layout)", "")
    report.table(["suspension", "lateral (m/s²)", "ratio", "thesis", "thesis ratio",
                  "yaw (rad/s²)", "ratio", "thesis", "thesis ratio"], truck_rows)

    # Ratio chart with the thesis's ratios.
    plt = report.plt
    figure, axes = plt.subplots(1, 2, figsize=(11, 4))
    names = VEHICLE_SUSPENSIONS[1:]
    for ax, (key, axis) in zip(axes, (("body_lateral_rms", "lateral"), ("body_yaw_rms", "yaw"))):
        stats = [_mean_sd(ratio(n, key)) for n in names]
        positions = np.arange(len(names))
        ax.bar(positions - 0.2, [m for m, _ in stats], 0.4, yerr=[s for _, s in stats],
               capsize=4, label="ours (mean ± sd over seeds)")
        thesis_ratios = [THESIS_BODY[n][axis] / THESIS_BODY["passive"][axis] if n in THESIS_BODY
                  else np.nan for n in names]
        ax.bar(positions + 0.2, thesis_ratios, 0.4, label="thesis Table 5.5")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xticks(positions, names)
        ax.set(ylabel=f"RMS car-body {axis} acceleration / passive (–)",
               title=f"car-body {axis} acceleration ratio")
        ax.legend(fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
    _suptitle(figure, parameters, 130)
    figure.tight_layout()
    report.save(figure, "vehicle_ratios", "RMS car-body acceleration ratios to passive "
                "(thesis Table 5.5)")

    # Amplitude spectra (Fig 5.19), on the first seed.
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in ("passive", "clipped-nsv", "nsf"):
        result = native.simulate_vehicle(name, seed=seeds[0], **run_options)
        for ax, column, unit in zip(axes, ("a_y_c", "a_phi_c"), ("m/s²", "rad/s²")):
            frequency, amplitude = result.amplitude_spectrum(column)
            band = (frequency > 0) & (frequency <= 10.0)
            ax.plot(frequency[band], amplitude[band], lw=0.8, label=LABELS[name])
            ax.set(xlabel="frequency (Hz)", ylabel=f"amplitude ({unit})")
    axes[0].set_title("(a) car-body lateral acceleration ÿ_c")
    axes[1].set_title("(b) car-body yaw acceleration φ̈_c")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    _suptitle(figure, f"Amplitude spectra (one-sided, rectangular window), seed {seeds[0]}\n"
              + parameters, 130)
    figure.tight_layout()
    report.save(figure, "vehicle_spectra", "Car-body acceleration amplitude spectra "
                "(thesis Fig 5.19)")


def comfort_section(report: Report, settings: Settings) -> None:
    speeds = list(settings.speeds_kmh)
    seeds = list(settings.comfort_seeds)
    n_y: Dict[str, List[Tuple[float, float]]] = {n: [] for n in COMFORT_SUSPENSIONS}
    for speed in speeds:
        rows = native.compare(COMFORT_SUSPENSIONS, seeds=seeds, speed_kmh=speed,
                              duration_s=settings.comfort_duration_s)
        for name in COMFORT_SUSPENSIONS:
            comfort = [r["summary"]["floor_comfort"] for r in rows if r["suspension"] == name]
            n_y[name].append((statistics.fmean(c[0]["n_y"] for c in comfort),
                              statistics.fmean(c[1]["n_y"] for c in comfort)))
    parameters = (f"CRH3 15-DOF, German low-interference track, {settings.comfort_duration_s:g} s runs, "
                  f"mean over seeds {', '.join(map(str, seeds))}; N_y = 6·a_YP95 "
                  "(Wd-weighted 5 s RMS, 95th percentile) at the floor over each truck centre")
    report.add("## 4. Ride comfort against speed", "", parameters + ".", "")
    figure, ax = report.plt.subplots(figsize=(8, 5))
    for name in COMFORT_SUSPENSIONS:
        lead = [v[0] for v in n_y[name]]
        trail = [v[1] for v in n_y[name]]
        line = ax.plot(speeds, lead, "o-", label=f"{name}, leading")[0]
        ax.plot(speeds, trail, "s--", color=line.get_color(), label=f"{name}, trailing")
    ax.set(xlabel="running speed (km/h)", ylabel="lateral comfort N_y = 6·a_YP95 (–)",
           title="Floor-point lateral ride comfort")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _suptitle(figure, parameters, 100, 8)
    figure.tight_layout()
    report.save(figure, "comfort_vs_speed", "Lateral ride comfort N_y at the floor points "
                "against speed")
    header = ["speed (km/h)"] + [f"{n} lead / trail" for n in COMFORT_SUSPENSIONS]
    table = [[f"{speed:g}"] + [f"{n_y[n][k][0]:.3f} / {n_y[n][k][1]:.3f}"
                               for n in COMFORT_SUSPENSIONS] for k, speed in enumerate(speeds)]
    report.table(header, table)
    report.add("UIC 513 scale: N < 1 very good, < 2 good, < 4 medium, < 5 poor. Runs shorter "
               "than the standard's 5 min have few windows, so the 95th percentile is rough.", "")


# --- running stability and the roller rig -----------------------------------------------------

# Thesis ch. 3.4.3 (type-C dampers on the roller rig): the best current at 160 and 350 km/h.
THESIS_RIG_BEST = {160.0: 0.4, 350.0: 0.8}
# The linear suspensions of the stability figures: (name, current A, label).
STABILITY_CASES = [("passive", 0.0, "passive hydraulic, c_sy = 10 kN·s/m"),
                   ("passive-on", 0.4, "MR passive-on 0.4 A (linearised at v_m = 0.02 m/s)")]


def _stability_figures(report: Report, speeds: List[float]) -> List[List[str]]:
    """Damping ratio of the least-damped mode against speed, and the root locus; returns the
    critical-speed rows."""
    figure, (left, right) = report.plt.subplots(1, 2, figsize=(11, 4.4))
    rows: List[List[str]] = []
    results: List[Dict[str, Any]] = []
    for name, current, label in STABILITY_CASES:
        result = native.stability(speeds, suspension=name, current=current)
        results.append(result)
        line = left.plot(result["speed_kmh"], result["damping_ratio"][:, 0], "o-", ms=3,
                         label=label)[0]
        right.plot(result["speed_kmh"], result["frequency_hz"][:, 0], "o-", ms=3,
                   color=line.get_color(), label=label)
        critical = result["critical_speed_kmh"]
        if critical is not None:
            left.axvline(critical, color=line.get_color(), ls=":", lw=1)
        rows.append([label, "stable throughout" if critical is None else f"{critical:.1f}"])
    left.axhline(0.0, color="black", lw=0.8)
    left.set(xlabel="speed (km/h)", ylabel="damping ratio ζ of the least-damped mode (–)",
             title="damping ratio (dotted: linear critical speed)")
    right.set(xlabel="speed (km/h)", ylabel="frequency (Hz)", title="its frequency")
    for axes in (left, right):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    parameters = ("Thesis vehicle (Table 5.4), linearised 15-DOF with Kalker's linear creep "
                  "theory, λ = 0.15 (docs/physics.md §9)")
    _suptitle(figure, parameters, 120)
    figure.tight_layout()
    report.save(figure, "stability_damping", "Damping ratio and frequency of the least-damped "
                "mode against speed")
    figure, ax = report.plt.subplots(figsize=(8, 5.5))
    result = results[0]
    colours = report.plt.get_cmap("viridis")
    span = max(result["speed_kmh"][-1] - result["speed_kmh"][0], 1.0)
    for speed, roots in zip(result["speed_kmh"], result["root_locus"]):
        shown = roots[(roots[:, 1] / (2 * np.pi) < 12.0) & (roots[:, 0] > -40.0)]
        ax.scatter(shown[:, 0], shown[:, 1] / (2 * np.pi), s=9,
                   color=colours((speed - result["speed_kmh"][0]) / span))
    ax.axvline(0.0, color="black", lw=0.8)
    bar = figure.colorbar(report.plt.cm.ScalarMappable(
        norm=report.plt.Normalize(result["speed_kmh"][0], result["speed_kmh"][-1]),
        cmap=colours), ax=ax)
    bar.set_label("speed (km/h)")
    ax.set(xlabel="Re λ (1/s)", ylabel="Im λ / 2π (Hz)",
           title="Root locus, passive hydraulic dampers (Re λ > −40 1/s, < 12 Hz shown)")
    ax.grid(True, alpha=0.3)
    _suptitle(figure, parameters, 100, 8)
    figure.tight_layout()
    report.save(figure, "stability_root_locus", "Root locus of the linearised vehicle over "
                "speed: a pair crossing Re λ = 0 is the onset of hunting")
    return rows


def _rig_heatmap(report: Report, grid: Dict[str, Any], parameters: str) -> None:
    """The rig grid's N_y as a heat map, `*` the best current per speed, `!` unstable."""
    n_y = grid["n_y"]
    figure, ax = report.plt.subplots(figsize=(1.6 + 1.3 * n_y.shape[1], 1.6 + 0.55 * n_y.shape[0]))
    image = ax.imshow(n_y, origin="lower", aspect="auto", cmap="viridis")
    finite = n_y[np.isfinite(n_y)]
    middle = 0.5 * (finite.min() + finite.max()) if finite.size else 0.0
    for s, speed_row in enumerate(n_y):
        for c, value in enumerate(speed_row):
            best = "*" if grid["current_a"][c] == grid["best_current"][s] else ""
            unstable = " !" if not grid["stable"][s, c] else ""
            text = "–" if not np.isfinite(value) else f"{value:.2f}{best}{unstable}"
            ax.text(c, s, text, ha="center", va="center", fontsize=8,
                    color="white" if np.isfinite(value) and value < middle else "black")
    ax.set_xticks(range(n_y.shape[1]), [f"{i:g} A" for i in grid["current_a"]])
    ax.set_yticks(range(n_y.shape[0]), [f"{v:g}" for v in grid["speed_kmh"]])
    ax.set(xlabel="coil current", ylabel="speed (km/h)",
           title="Roller-rig grid: N_y (* best current, ! EN 14363 unstable)")
    figure.colorbar(image, ax=ax).set_label("N_y = 6·a_YP95, worse floor point (–)")
    _suptitle(figure, parameters, 90, 8)
    figure.tight_layout()
    report.save(figure, "rig_heatmap", "Roller-rig grid of thesis chapter 3: lateral comfort "
                "N_y per passive-on current and speed")


def stability_section(report: Report, settings: Settings) -> None:
    report.add("## 5. Running stability and the roller-rig grid (thesis ch. 3)", "",
               "The thesis vehicle with the creep contact (docs/physics.md §8–9). Linear: the "
               "15-DOF linearised at each speed, its least-damped mode and every eigenvalue.", "")
    rows = _stability_figures(report, list(settings.stability_speeds_kmh))
    report.table(["suspension", "linear critical speed (km/h)"], rows)
    grid = rig(list(settings.rig_speeds_kmh), list(settings.rig_currents_a),
               spectrum="chinese", duration_s=settings.rig_duration_s)
    parameters = (f"Thesis vehicle, creep contact, passive-on MR (type-C, Table 4.2), Chinese "
                  f"high-speed spectrum, seed 1, {settings.rig_duration_s:g} s per cell")
    report.add("### Roller-rig grid", "", parameters + ".", "")
    _rig_heatmap(report, grid, parameters)
    table: List[List[str]] = []
    for s, speed in enumerate(grid["speed_kmh"]):
        best = grid["best_current"][s]
        thesis = THESIS_RIG_BEST.get(float(speed))
        unstable = [f"{i:g}" for i, ok in zip(grid["current_a"], grid["stable"][s]) if not ok]
        table.append([f"{speed:g}", "–" if not np.isfinite(best) else f"{best:g}",
                      "–" if thesis is None else f"{thesis:g}",
                      ", ".join(unstable) if unstable else "none"])
    report.table(["speed (km/h)", "best current (A)", "thesis best (A)",
                  "EN 14363 unstable at (A)"], table)
    report.add("The thesis measured an interior optimum with type-C dampers (0.4 A at 160 km/h, "
               "0.8 A at 350 km/h); docs/physics.md §9 explains where and why the simulated "
               "grid agrees and where it does not (this vehicle hunts with creep from about "
               "144 km/h).", "")


def run(out: pathlib.Path, settings: Settings, quick: bool) -> pathlib.Path:
    """Runs every section, writing figures and ``report.md`` into `out`; returns the report."""
    out.mkdir(parents=True, exist_ok=True)
    report = Report(out)
    started = time.perf_counter()
    report.add("# mrtrain validation against the thesis", "",
               f"mrtrain {native.__version__}; "
               f"`python -m mrtrain.validate{' --quick' if quick else ''}`; "
               f"15-DOF runs of {settings.duration_s:g} s, seeds {list(settings.seeds)}; comfort "
               f"sweep {settings.comfort_duration_s:g} s runs at "
               f"{', '.join(f'{v:g}' for v in settings.speeds_kmh)} km/h. SI units unless "
               "stated.", "")
    damper_section(report)
    quarter_car_section(report)
    vehicle_section(report, settings)
    comfort_section(report, settings)
    stability_section(report, settings)
    report.add("---", "", f"Figures: {', '.join(report.figures)}. "
               f"Generated in {time.perf_counter() - started:.1f} s.")
    return report.write()


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m mrtrain.validate",
        description="Regenerate the thesis comparisons as PNG figures and a Markdown report.")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("mrtrain-validate"),
                        help="output directory (default: mrtrain-validate)")
    parser.add_argument("--quick", action="store_true",
                        help="short runs (6 s, 2 seeds, 3 speeds, a 2 × 3 rig grid) for CI; "
                             "default: 30 s runs over 10 seeds, comfort from 60 s runs at 7 "
                             "speeds, the thesis's 8 × 6 rig grid")
    arguments = parser.parse_args(argv)
    settings = Settings.quick() if arguments.quick else Settings.full()
    report = run(arguments.out, settings, arguments.quick)
    print(f"wrote {report} and {len(list(arguments.out.glob('*.png')))} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
