"""Python overhead of the vehicle bindings (not a pytest test; run by hand):

    python python/benchmarks/bench_vehicle.py [--cargo] [--repeat 10] [--batch 64]

1. One 30 s 15-DOF run (CRH3, 300 km/h, German low track seed 1, clipped NSV, 1 ms RK4, 1 kHz
   control) through `mrtrain.simulate_vehicle`, against the Rust criterion bench `cargo bench
   --bench closed_loop` (`closed_loop_30s/clipped-nsv` simulates on a pre-built track, so the
   Rust reference is that plus `track_generation_30s_300kmh`; `simulate_vehicle` generates the
   track in every call). `--cargo` runs the criterion bench first (quick settings); otherwise
   the estimates of its last run are read from `target/criterion`. Budget: within 10 %.
2. A batch of `--batch` 30 s runs (4 suspensions × seeds) through `mrtrain.compare` on one
   thread and on every core, with the GIL released: wall time and speed-up; the same runs as
   `simulate_vehicle` calls from a pool of Python threads (only faster than one thread if the
   GIL is released during a run); and how far a pure-Python loop on another thread gets while
   the batch runs.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import pathlib
import statistics
import subprocess
import threading
import time
from typing import Callable, Dict, List, Optional

import mrtrain

REPO = pathlib.Path(__file__).resolve().parents[2]
SUSPENSIONS = ["passive", "passive-off", "clipped-nsv", "nsf"]


def timed(function: Callable[[], object], repeat: int) -> List[float]:
    """Wall times (s) of `repeat` calls, after one warm-up call."""
    function()
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return times


def criterion_estimate(group: str, name: str) -> Optional[Dict[str, float]]:
    """Median and mean (s) of a criterion benchmark's last run, if it has been run."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    path = target / "criterion" / group / name / "new" / "estimates.json"
    if not path.exists():
        return None
    estimates = json.loads(path.read_text())
    return {k: estimates[k]["point_estimate"] * 1e-9 for k in ("median", "mean")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cargo", action="store_true", help="run `cargo bench --bench closed_loop`")
    parser.add_argument("--repeat", type=int, default=10, help="timed single runs (default 10)")
    parser.add_argument("--batch", type=int, default=64, help="runs in the batch (default 64)")
    arguments = parser.parse_args()
    cores = os.cpu_count() or 1

    if arguments.cargo:
        subprocess.run(
            ["cargo", "bench", "--bench", "closed_loop", "--", "--warm-up-time", "1",
             "--measurement-time", "3"],
            cwd=REPO, check=True,
        )

    print(f"mrtrain {mrtrain.__version__}, {cores} cores")
    single = timed(lambda: mrtrain.simulate_vehicle("clipped-nsv"), arguments.repeat)
    py_median, py_min = statistics.median(single), min(single)
    print(f"\n1. 30 s clipped-NSV run through Python ({arguments.repeat} runs): "
          f"median {py_median * 1e3:.1f} ms, min {py_min * 1e3:.1f} ms")
    run = criterion_estimate("closed_loop_30s", "clipped-nsv")
    track = criterion_estimate("track_generation_30s_300kmh", "")
    if run is None or track is None:
        print("   (no criterion estimates: run with --cargo, or `cargo bench --bench closed_loop`)")
    else:
        rust = run["median"] + track["median"]
        print(f"   Rust criterion: closed_loop_30s/clipped-nsv {run['median'] * 1e3:.1f} ms + "
              f"track_generation {track['median'] * 1e3:.1f} ms = {rust * 1e3:.1f} ms")
        overhead = py_median / rust - 1
        verdict = "within" if abs(overhead) <= 0.10 else "OUTSIDE"
        print(f"   Python / Rust = {py_median / rust:.3f} ({100 * overhead:+.1f} %): "
              f"{verdict} the 10 % budget")

    # The fixed cost of a call (argument handling, configuration, validation, result object):
    # a 1-sample run on an ideal track.
    tiny = timed(lambda: mrtrain.simulate_vehicle(duration_s=1e-3, track={"kind": "ideal"}), 200)
    print(f"   fixed cost of a call (1-step run, ideal track): median "
          f"{statistics.median(tiny) * 1e6:.0f} µs")

    seeds = list(range(1, arguments.batch // len(SUSPENSIONS) + 1))
    runs = len(seeds) * len(SUSPENSIONS)
    print(f"\n2. batch of {runs} runs of 30 s ({len(SUSPENSIONS)} suspensions × {len(seeds)} seeds)")
    started = time.perf_counter()
    sequential = mrtrain.compare(SUSPENSIONS, seeds=seeds, threads=1, progress=False)
    one = time.perf_counter() - started
    print(f"   mrtrain.compare, 1 thread:  {one:.2f} s ({one / runs * 1e3:.0f} ms per run)")

    started = time.perf_counter()
    parallel = mrtrain.compare(SUSPENSIONS, seeds=seeds, progress=False)
    many = time.perf_counter() - started
    assert [r["summary"] for r in parallel] == [r["summary"] for r in sequential]
    print(f"   mrtrain.compare, {cores} threads: {many:.2f} s, speed-up {one / many:.2f}× "
          "(identical summaries)")

    # The GIL is released during a batch: a pure-Python loop on another thread keeps running.
    def spin_while(work: Callable[[], object]) -> float:
        """Iterations per second of a pure-Python loop on another thread while `work` runs."""
        count = [0]
        stop = threading.Event()

        def spin() -> None:
            while not stop.is_set():
                count[0] += 1

        spinner = threading.Thread(target=spin)
        started = time.perf_counter()
        spinner.start()
        work()
        stop.set()
        spinner.join()
        return count[0] / (time.perf_counter() - started)

    alone = spin_while(lambda: time.sleep(1.0))
    beside = spin_while(lambda: mrtrain.compare(SUSPENSIONS, seeds=seeds, threads=1, progress=False))
    print(f"   a Python loop on another thread runs at {beside / alone:.0%} of its idle-machine "
          "speed during compare(threads=1) (the GIL is released)")

    jobs = [(name, seed) for seed in seeds for name in SUSPENSIONS]
    started = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=cores) as pool:
        results = list(pool.map(lambda job: mrtrain.simulate_vehicle(job[0], seed=job[1]).summary,
                                jobs))
    pooled = time.perf_counter() - started
    assert results == [r["summary"] for r in sequential]
    print(f"   simulate_vehicle from {cores} Python threads: {pooled:.2f} s, speed-up "
          f"{one / pooled:.2f}× over compare on 1 thread")


if __name__ == "__main__":
    main()
