"""Gain tuning (``mrtrain tune`` from Python, docs/physics.md §12.4) and its Pareto figure.

``tune(law, ...)`` runs the Rust tuner (``study::tune``: Nelder–Mead over the gains' bounds,
ratios to passive at the floor points over speeds × seeds, force/stroke limits and the EN 14363
bogie criterion as penalties), then a sweep over a grid of the gains' bounds whose
non-dominated points are the Pareto fronts: car-body comfort against the truck (bogie) lateral
acceleration and against the peak damper force. ``pareto_figure(result)`` draws both fronts.
Needs the ``sweep`` extra (pandas, tqdm); the figure matplotlib (``validate``).
"""

from __future__ import annotations

import dataclasses
import os
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Union

from . import _native
from .sweeps import Progress, require

if TYPE_CHECKING:
    import pandas

#: The assessment of one set of gains (``study::tune::Assessment``): ratios to passive, peak
#: force (N) and stroke (m), the worst EN 14363 ratio, the comfort ratio and the penalty.
ASSESSMENT = [
    "comfort",
    "penalty",
    "nmv_ratio",
    "nmv_ratio_sd",
    "wd_rms_ratio",
    "sperling_ratio",
    "body_lateral_ratio",
    "body_lateral_ratio_sd",
    "truck_lateral_ratio",
    "truck_lateral_ratio_sd",
    "peak_force_n",
    "peak_stroke_m",
    "bogie_worst_ratio",
]


@dataclasses.dataclass
class TuneResult:
    """What :func:`tune` found."""

    #: The tuned law, objective and actuation names.
    law: str
    objective: str
    actuation: str
    #: Gain names in the law's order, with their bounds ``(lower, upper)`` (SI units).
    bounds: Dict[str, "tuple[float, float]"]
    #: The preset's gains and the best gains found, by name.
    start_gains: Dict[str, float]
    best_gains: Dict[str, float]
    #: Their assessments (``ASSESSMENT`` keys; the objective value is comfort + penalty).
    start: Dict[str, float]
    best: Dict[str, float]
    #: Nelder–Mead iterations.
    iterations: int
    #: Every evaluation: ``evaluation``, ``value``, ``best`` (so far) and the gains.
    history: "pandas.DataFrame"
    #: Every point of the Pareto sweep: the gains, the assessment, and whether it is on the
    #: front against the bogie acceleration (``front_bogie``) and the peak force
    #: (``front_force``).
    pareto: "pandas.DataFrame"
    #: The whole report as the Rust tuner gives it (JSON-like).
    report: Dict[str, Any]


def _nan(value: Optional[float]) -> float:
    return float("nan") if value is None else float(value)


def tune(
    law: str,
    *,
    objective: str = "nmv",
    actuation: str = "mr",
    speeds_kmh: Sequence[float] = (300.0,),
    seeds: Sequence[int] = (1, 2, 3, 4, 5),
    max_force_n: Optional[float] = None,
    max_stroke_m: Optional[float] = None,
    duration_s: float = 30.0,
    max_iterations: int = 40,
    pareto_points: int = 5,
    config: Optional[Any] = None,
    threads: Optional[int] = None,
    progress: bool = True,
) -> TuneResult:
    """Tunes ``law``'s gains (``nsv``, ``nsf``, ``skyhook``, ``groundhook``, ``hybrid``,
    ``modal-skyhook``) for ``objective`` (``nmv``, ``wd-rms``, ``sperling``, ``weighted``) with
    ``actuation`` ``mr`` or ``semi-active``, as ``mrtrain tune`` does, then sweeps
    ``pareto_points`` values per gain over the bounds for the Pareto fronts (0: none). The
    runs use ``threads`` Rust threads (default: every core) with the GIL released (Ctrl-C
    stops them and raises ``KeyboardInterrupt``); ``progress`` shows tqdm bars (evaluations, then the sweep's runs). ``config`` is a base
    run config (dict, TOML text or file). Bad input raises ``ValueError`` naming it.
    """
    require("pandas", "sweep", "mrtrain.tune")
    import pandas

    bars: Dict[str, Progress] = {}

    def on_progress(stage: str, count: int) -> None:
        if stage == "evaluation":
            if "evaluation" not in bars:
                bars["evaluation"] = Progress(True, None, "evaluations", "eval")
            bars["evaluation"].update()
        else:
            if "pareto" not in bars:
                if "evaluation" in bars:
                    bars["evaluation"].close()
                bars["pareto"] = Progress(True, count, "Pareto sweep", "run")
            bars["pareto"].update()

    try:
        report: Dict[str, Any] = _native.tune(
            law,
            objective=objective,
            actuation=actuation,
            speeds_kmh=list(speeds_kmh),
            seeds=list(seeds),
            max_force_n=max_force_n,
            max_stroke_m=max_stroke_m,
            duration_s=duration_s,
            max_iterations=max_iterations,
            pareto_points=pareto_points,
            config=config,
            threads=threads,
            progress=on_progress if progress else None,
        )
    finally:
        for bar in bars.values():
            bar.close()
    names: List[str] = [b["name"] for b in report["bounds"]]

    def assessment(a: Dict[str, Any]) -> Dict[str, float]:
        return {key: _nan(a[key]) for key in ASSESSMENT}

    history = pandas.DataFrame(
        [
            {"evaluation": e["index"], "value": e["value"], "best": e["best"], **dict(zip(names, e["x"]))}
            for e in report["history"]
        ]
    )
    bogie, force = set(report["pareto_front_bogie"]), set(report["pareto_front_force"])
    pareto = pandas.DataFrame(
        [
            {
                **dict(zip(names, x)),
                **assessment(a),
                "front_bogie": k in bogie,
                "front_force": k in force,
            }
            for k, (x, a) in enumerate(report["swept"])
        ],
        columns=[*names, *ASSESSMENT, "front_bogie", "front_force"],
    )
    return TuneResult(
        law=report["law"],
        objective=report["objective"],
        actuation=report["actuation"],
        bounds={b["name"]: (b["lower"], b["upper"]) for b in report["bounds"]},
        start_gains=dict(zip(names, report["start_gains"])),
        best_gains=dict(zip(names, report["best_gains"])),
        start=assessment(report["start"]),
        best=assessment(report["best"]),
        iterations=report["iterations"],
        history=history,
        pareto=pareto,
        report=report,
    )


def pareto_figure(
    result: TuneResult, path: Optional[Union[str, "os.PathLike[str]"]] = None
) -> Any:
    """The Pareto fronts of a :func:`tune` result: the comfort ratio to passive against the
    truck lateral RMS ratio (left) and the peak damper force in kN (right); every swept point in
    grey, the non-dominated ones joined in red, the preset's and the best gains marked. Returns
    the matplotlib ``Figure``; saves it to ``path`` (format from the suffix) when given."""
    require("matplotlib", "validate", "mrtrain.pareto_figure")
    from matplotlib.figure import Figure

    figure = Figure(figsize=(9.0, 3.6), constrained_layout=True)
    axes = figure.subplots(1, 2)
    table = result.pareto
    panels = (
        ("truck_lateral_ratio", "front_bogie", 1.0, "truck lateral RMS ratio to passive"),
        ("peak_force_n", "front_force", 1e-3, "peak damper force (kN)"),
    )
    for ax, (column, front, scale, label) in zip(axes, panels):
        ax.plot(table[column] * scale, table["comfort"], ".", color="0.65", label="gain sweep")
        on_front = table[table[front]].sort_values("comfort")
        ax.plot(on_front[column] * scale, on_front["comfort"], "o-", color="C3", label="Pareto front")
        for name, a, marker in (("preset", result.start, "s"), ("tuned", result.best, "*")):
            ax.plot(a[column] * scale, a["comfort"], marker, color="k", markersize=8, label=name)
        ax.set_xlabel(label)
        ax.set_ylabel(f"{result.objective} ratio to passive")
        ax.grid(True, linewidth=0.3)
    axes[0].legend(fontsize=7)
    figure.suptitle(f"{result.actuation} {result.law}: comfort trade-offs")
    if path is not None:
        figure.savefig(os.fspath(path), dpi=110)
    return figure
