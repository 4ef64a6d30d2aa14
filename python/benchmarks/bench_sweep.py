"""Sweep throughput: runs of 30 s (simulated) per second of wall time, on the local backend
(Rust threads) and through a Dask ``LocalCluster`` (worker processes, one thread each), and the
Dask per-task overhead.

    python python/benchmarks/bench_sweep.py [--runs 32] [--duration 30] [--workers 2]
        [--batch-sizes 16,32] [--repeat 3] [--worker-profile on|off] [--json]

Each configuration is timed ``--repeat`` times, the backends taking turns within a repeat (the
median and the spread are printed, and the median of the per-repeat ratios: the machine may be
shared, and its speed drifts). The cluster is started once before the timings (its start-up time is
printed apart). Every Dask table is checked to equal the local one bit for bit (all columns but
``wall_time_s``). The per-task overhead is measured on a sweep of near-empty runs (10 ms
simulated, one run per task): ``(Dask wall − local wall) · workers / tasks``.
``--worker-profile off`` starts the workers with Dask's statistical profiler off
(``distributed.worker.profile.enabled``; it samples every thread's stack every 10 ms, CPU the
Rust runs do not get on a machine whose cores the workers fill). Needs the ``dask`` extra.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any, Callable, Dict, List

import mrtrain


def description(runs: int, duration_s: float) -> Dict[str, Any]:
    """``runs`` runs (passive and clipped NSV over seeds) of ``duration_s`` each."""
    seeds = list(range(1, (runs + 1) // 2 + 1))
    return {
        "base": {"duration_s": duration_s},
        "grid": {"suspensions": ["passive", "clipped-nsv"], "seeds": seeds},
    }


def timed(repeat: int, run: Callable[[], Any]) -> "tuple[List[float], Any]":
    walls, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = run()
        walls.append(time.perf_counter() - start)
    return walls, result


def summary(walls: List[float], runs: int) -> Dict[str, float]:
    rates = sorted(runs / w for w in walls)
    return {
        "wall_median_s": statistics.median(walls),
        "runs_per_s_median": statistics.median(rates),
        "runs_per_s_min": rates[0],
        "runs_per_s_max": rates[-1],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=32)
    parser.add_argument("--duration", type=float, default=30.0, help="simulated s per run")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--batch-sizes", default="16,32")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--overhead-tasks", type=int, default=64)
    parser.add_argument(
        "--worker-profile", choices=["on", "off"], default="on",
        help="Dask's statistical profiler in the workers (default on, as Dask starts them)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    import dask
    import distributed

    sweep = description(args.runs, args.duration)
    runs = len(mrtrain._native.sweep_runs(sweep))
    report: Dict[str, Any] = {
        "runs": runs,
        "duration_s": args.duration,
        "workers": args.workers,
        "worker_profile": args.worker_profile,
    }
    started = time.perf_counter()
    profile = {"distributed.worker.profile.enabled": args.worker_profile == "on"}
    with dask.config.set(profile), distributed.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        client.run(lambda: __import__("mrtrain"))  # import in every worker before timing
        report["cluster_start_s"] = time.perf_counter() - started
        batches = [int(b) for b in args.batch_sizes.split(",")]
        backends: Dict[str, Callable[[], Any]] = {
            "local": lambda: mrtrain.sweep(sweep, threads=args.workers, progress=False)
        }
        for batch in batches:
            backends[f"dask_batch_{batch}"] = lambda batch=batch: mrtrain.sweep(
                sweep, backend="dask", client=client, batch_size=batch, progress=False
            )
        for run in backends.values():  # warm up: the first sweep of a process is slower
            run()
        # The backends take turns within each repeat: this VM's speed drifts over minutes, and
        # timing every local repeat before every Dask one measured the drift (81-93 %).
        walls: Dict[str, List[float]] = {name: [] for name in backends}
        tables: Dict[str, Any] = {}
        for _ in range(args.repeat):
            for name, run in backends.items():
                start = time.perf_counter()
                tables[name] = run()
                walls[name].append(time.perf_counter() - start)
        report["local"] = summary(walls["local"], runs)
        reference = tables["local"].drop(columns="wall_time_s")
        for batch in batches:
            name = f"dask_batch_{batch}"
            entry = summary(walls[name], runs)
            entry["identical_to_local"] = tables[name].drop(columns="wall_time_s").equals(reference)
            entry["relative_to_local"] = (
                entry["runs_per_s_median"] / report["local"]["runs_per_s_median"]
            )
            # the ratio within each repeat, local and Dask timed back to back
            paired = sorted(l / d for l, d in zip(walls["local"], walls[name]))
            entry["relative_to_local_paired_median"] = statistics.median(paired)
            report[name] = entry
        tiny = description(args.overhead_tasks, 0.01)
        tasks = len(mrtrain._native.sweep_runs(tiny))
        local_tiny, _ = timed(
            args.repeat, lambda: mrtrain.sweep(tiny, threads=args.workers, progress=False)
        )
        dask_tiny, _ = timed(
            args.repeat,
            lambda: mrtrain.sweep(tiny, backend="dask", client=client, batch_size=1, progress=False),
        )
        overheads = sorted(
            (d - l) * args.workers / tasks for d, l in zip(dask_tiny, local_tiny)
        )
        report["per_task_overhead_ms"] = {
            "median": 1e3 * statistics.median(overheads),
            "min": 1e3 * overheads[0],
            "max": 1e3 * overheads[-1],
            "tasks": tasks,
        }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(
        f"{runs} runs of {args.duration:g} s, {args.workers} workers, {args.repeat} repeats,"
        f" worker profiler {args.worker_profile}"
    )
    for key, entry in report.items():
        if isinstance(entry, dict) and "runs_per_s_median" in entry:
            extra = ""
            if "relative_to_local" in entry:
                extra = (
                    f"  {100 * entry['relative_to_local']:.1f} % of local (paired:"
                    f" {100 * entry['relative_to_local_paired_median']:.1f} %), identical:"
                    f" {entry['identical_to_local']}"
                )
            print(
                f"{key:>14}: {entry['runs_per_s_median']:.3f} runs/s (min {entry['runs_per_s_min']:.3f},"
                f" max {entry['runs_per_s_max']:.3f}){extra}"
            )
    o = report["per_task_overhead_ms"]
    print(
        f"cluster start {report['cluster_start_s']:.1f} s; per-task overhead {o['median']:.1f} ms"
        f" (min {o['min']:.1f}, max {o['max']:.1f}; {o['tasks']} one-run tasks)"
    )


if __name__ == "__main__":
    main()
