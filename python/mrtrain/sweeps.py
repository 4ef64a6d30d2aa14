"""Sweeps: one description of many 15-DOF runs, executed by the Rust core, as a tidy table;
and the roller-rig grid (:func:`rig`), a sweep of its own on the same backends.

A sweep description (the ``study::sweep`` schema, also read by ``mrtrain sweep --config``) is a
dict, TOML text or a TOML file: ``base`` (a run config) with ``grid`` — ``speeds_kmh``,
``suspensions`` (preset names), ``currents_a`` (passive-on MR), ``gains`` (``law``,
``actuation``, ``values``: a list per gain), ``seeds``, ``contacts`` — or a list ``runs`` of
``{"label": ..., "config": {...}}``. The Rust core expands it into self-contained run
descriptions (JSON text) and runs them:

- ``backend="local"``: one call into the extension, every core (Rust threads, GIL released);
- ``backend="dask"``: batches of ``batch_size`` descriptions shipped to the workers of a
  ``distributed`` cluster (a ``distributed.Client`` or a scheduler address), each executed in
  its worker by the same Rust code (:func:`run_batch`).

Both give the same rows bit for bit (each run's numbers depend on its description only); only
``wall_time_s`` differs. The table is a pandas DataFrame with the configuration columns
(``run``, ``suspension``, ``speed_kmh``, ``speed_m_s``, ``seed``, ``contact``, ``current_a``, the
gains by name), the measures (units in the names) and ``wall_time_s``. Needs the ``sweep``
extra (pandas, tqdm); the Dask backend the ``dask`` extra.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

from . import _native

if TYPE_CHECKING:
    import distributed
    import pandas

#: A sweep description: a dict of the schema, TOML text, or the path of a TOML file.
Description = Union[Mapping[str, Any], str, "os.PathLike[str]"]


def require(module: str, extra: str, what: str) -> ModuleType:
    """Imports an optional dependency, or raises ImportError telling which extra brings it."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        raise ImportError(
            f"{what} needs `{module}`: pip install 'mrtrain[{extra}]' ({error})"
        ) from error


class Progress:
    """A tqdm bar on stderr, or nothing (``enabled=False``, for scripts): the bars of ``sweep``,
    ``rig`` and ``tune``, and of the extension's ``compare`` (which opens one and steps it from
    its worker threads)."""

    def __init__(self, enabled: bool, total: Optional[int], description: str, unit: str) -> None:
        self.bar: Any = None
        if enabled:
            tqdm = require("tqdm", "sweep", "progress bars")
            self.bar = tqdm.tqdm(total=total, desc=description, unit=unit)

    def update(self, steps: int = 1) -> None:
        if self.bar is not None:
            self.bar.update(steps)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_batch(runs: Sequence[str], threads: int = 1) -> List[Dict[str, Any]]:
    """Runs a batch of run descriptions (from ``_native.sweep_runs``) in this process on
    ``threads`` Rust threads with the GIL released: the task a Dask worker executes."""
    return _native.run_sweep(list(runs), threads=threads)


def dask_rows(
    runs: List[str],
    client: Union["distributed.Client", str],
    batch_size: int,
    threads: int,
    progress: Progress,
) -> List[Dict[str, Any]]:
    """The rows of ``runs`` computed on a Dask cluster, in the order of ``runs``."""
    distributed = require("distributed", "dask", "backend='dask'")
    own = None
    if isinstance(client, str):
        client = own = distributed.Client(client)
    elif not isinstance(client, distributed.Client):
        raise TypeError(
            "`client` must be a distributed.Client or a scheduler address, "
            f"got {type(client).__name__}"
        )
    try:
        # The batches keep the runs of one track (the suspensions or currents of a speed and
        # seed) together, so each track is generated once, in one worker; the runs of a track
        # mix the cheap and costly runs, so the batches cost about the same (Rust:
        # study::sweep::batches). Not consecutive slices of the run list: a grid lists its runs
        # axis by axis, and slices would give one worker the expensive half.
        members = _native.sweep_batches(runs, batch_size)
        batches = [[runs[i] for i in batch] for batch in members]
        futures = client.map(run_batch, batches, threads=threads, pure=False)
        index = {future.key: k for k, future in enumerate(futures)}
        rows: List[Optional[Dict[str, Any]]] = [None] * len(runs)
        try:
            for future in distributed.as_completed(futures):
                k = index[future.key]
                for i, row in zip(members[k], future.result()):
                    rows[i] = row
                progress.update(len(batches[k]))
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        if own is not None:
            own.close()
    return [row for row in rows if row is not None]


def batch_rows(
    runs: List[str],
    *,
    backend: str,
    client: Optional[Union["distributed.Client", str]],
    batch_size: int,
    threads: Optional[int],
    progress: bool,
    description: str,
    unit: str,
) -> List[Dict[str, Any]]:
    """The rows of ``runs`` (run descriptions from the extension), in their order, from the
    backend of :func:`sweep` (its arguments, checked here), with a tqdm bar of ``description``
    counting ``unit``\ s: what :func:`sweep` and :func:`rig` run."""
    if backend not in ("local", "dask"):
        raise ValueError(f"`backend` = {backend!r} must be 'local' or 'dask'")
    if isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
        raise ValueError(f"`batch_size` = {batch_size!r} must be an integer >= 1")
    if backend == "dask" and client is None:
        raise ValueError(
            "backend='dask' needs `client`: a distributed.Client or a scheduler address"
        )
    bar = Progress(progress, len(runs), description, unit)
    try:
        if backend == "local":
            callback: Optional[Callable[[], None]] = bar.update if progress else None
            return _native.run_sweep(runs, threads=threads, progress=callback)
        assert client is not None
        return dask_rows(runs, client, batch_size, threads or 1, bar)
    finally:
        bar.close()


def sweep(
    description: Optional[Description] = None,
    *,
    backend: str = "local",
    client: Optional[Union["distributed.Client", str]] = None,
    batch_size: int = 16,
    threads: Optional[int] = None,
    progress: bool = True,
) -> "pandas.DataFrame":
    """Runs every run of the sweep ``description`` and returns one row per run (table order:
    contact, speed, suspension, seed) as a pandas DataFrame.

    ``backend="local"`` runs on ``threads`` Rust threads (default: every core);
    ``backend="dask"`` sends batches of ``batch_size`` runs to ``client`` (a
    ``distributed.Client``, or a scheduler address to connect to for this call), each batch on
    ``threads`` Rust threads in its worker (default 1: the workers' own threads are the
    parallelism). ``progress`` shows a tqdm bar (off for scripts). An invalid description or a
    failed run raises ``ValueError`` naming the run and the field; Ctrl-C on the local backend
    stops the runs and raises ``KeyboardInterrupt``.
    """
    require("pandas", "sweep", "mrtrain.sweep")
    import pandas

    runs = _native.sweep_runs(description)
    rows = batch_rows(
        runs,
        backend=backend,
        client=client,
        batch_size=batch_size,
        threads=threads,
        progress=progress,
        description="sweep",
        unit="run",
    )
    return pandas.DataFrame(rows)


def rig(
    speeds_kmh: Sequence[float],
    currents: Sequence[float],
    *,
    spectrum: Optional[str] = None,
    duration_s: float = 30.0,
    vehicle: str = "thesis",
    force_scale: float = 1.0,
    backend: str = "local",
    client: Optional[Union["distributed.Client", str]] = None,
    batch_size: int = 16,
    threads: Optional[int] = None,
    progress: bool = True,
) -> Dict[str, Any]:
    """The roller-rig grid of thesis chapter 3 (``mrtrain rig``): passive-on MR dampers at each
    of ``currents`` (A) and each of ``speeds_kmh``, creep contact, ``duration_s`` per cell on
    the random track of ``spectrum`` (``"german-low"``, ``"german-high"``, ``"chinese"``), the
    damper forces scaled by ``force_scale`` (``vehicle``: ``"thesis"`` or ``"creep-default"``).

    The grid is a sweep (``_native.rig_runs``) run by a backend of :func:`sweep` —
    ``backend="local"`` (Rust threads, the cells of a speed on one shared track) or
    ``backend="dask"`` (batches of ``batch_size`` cells on ``client``'s workers), with the same
    ``threads``, ``progress`` (a tqdm bar of the cells) and Ctrl-C behaviour — and both give
    the same grid bit for bit.

    Returns a dict of NumPy arrays, speeds × currents: ``n_y`` (6·a_YP95 at the worse floor
    point, NaN without a 5 s window), ``body_wd_rms`` (m/s²), ``bogie_p95_1s_rms`` (m/s²),
    ``stable`` (EN 14363; False also where the run was too short to tell), and
    ``best_current`` (per speed the current of lowest ``n_y``, A, NaN without comfort), with
    ``speed_kmh`` and ``current_a``.
    """
    speeds, currents = list(speeds_kmh), list(currents)
    runs = _native.rig_runs(
        speeds,
        currents,
        spectrum=spectrum,
        duration_s=duration_s,
        vehicle=vehicle,
        force_scale=force_scale,
    )
    rows = batch_rows(
        runs,
        backend=backend,
        client=client,
        batch_size=batch_size,
        threads=threads,
        progress=progress,
        description="rig",
        unit="cell",
    )
    return _native.rig_grid(speeds, currents, rows)
