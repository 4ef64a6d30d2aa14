"""Sweeps (``mrtrain.sweep``) on the local backend and on a real Dask ``LocalCluster``, and the
tuner (``mrtrain.tune``) with its Pareto sweep and figure."""

from __future__ import annotations

import io
import json
import pathlib
import subprocess
from typing import Any, Dict, List

import numpy as np
import pytest

import mrtrain
from mrtrain import _native

pandas = pytest.importorskip("pandas", reason="pandas is in the `sweep` extra: pip install '.[sweep]'")

SMALL: Dict[str, Any] = {
    "base": {"duration_s": 6.0},
    "grid": {"suspensions": ["passive", "nsf"], "seeds": [3, 4], "speeds_kmh": [250.0, 300.0]},
}


def without_wall_time(table: Any) -> Any:
    return table.drop(columns="wall_time_s")


def test_a_local_sweep_gives_the_runs_own_numbers() -> None:
    table = mrtrain.sweep(SMALL, progress=False)
    assert len(table) == 2 * 2 * 2
    assert list(table.columns[:7]) == [
        "run", "suspension", "speed_kmh", "speed_m_s", "seed", "contact", "current_a",
    ]
    assert list(table["run"]) == list(range(8))
    # table order: speed, then suspension, then seed
    assert list(table["speed_kmh"]) == [250.0] * 4 + [300.0] * 4
    assert list(table["suspension"]) == ["passive", "passive", "nsf", "nsf"] * 2
    assert list(table["seed"]) == [3, 4] * 4
    # each row is bit for bit the same run through simulate_vehicle (an independent entry point)
    for k in (0, 3, 6):
        row = table.iloc[k]
        result = mrtrain.simulate_vehicle(
            row["suspension"], seed=int(row["seed"]), speed_kmh=row["speed_kmh"], duration_s=6.0
        )
        summary = result.summary
        assert row["body_lateral_rms_m_s2"] == summary["body_lateral_rms"]
        assert row["truck_lateral_rms_2_m_s2"] == summary["truck_lateral_rms"][1]
        assert row["floor_n_y_1"] == summary["floor_comfort"][0]["n_y"]
        forces = np.stack([result[f"{d}_force"] for d in ("ll", "lr", "tl", "tr")])
        assert row["peak_force_n"] == np.max(np.abs(forces))


def test_a_dask_local_cluster_gives_exactly_the_local_table() -> None:
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is in the `dask` extra: pip install '.[dask]'"
    )
    local = mrtrain.sweep(SMALL, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        # batches of 3: uneven, so the last batch is short and the batches finish out of order
        on_dask = mrtrain.sweep(SMALL, backend="dask", client=client, batch_size=3, progress=False)
        pids = client.run(lambda: __import__("os").getpid())
        assert len(set(pids.values())) == 2, "two worker processes"
        by_address = mrtrain.sweep(
            SMALL, backend="dask", client=cluster.scheduler_address, batch_size=8, progress=False
        )
    pandas.testing.assert_frame_equal(without_wall_time(on_dask), without_wall_time(local), check_exact=True)
    pandas.testing.assert_frame_equal(without_wall_time(by_address), without_wall_time(local), check_exact=True)


def test_run_descriptions_are_self_contained_json() -> None:
    runs = _native.sweep_runs(SMALL)
    assert len(runs) == 8
    first = json.loads(runs[0])
    assert first["columns"]["suspension"] == "passive"
    assert first["config"]["speed_m_s"] == 250.0 / 3.6
    assert first["config"]["track"]["seed"] == 3
    # a batch run in two pieces, in reverse, gives the rows of the whole
    whole = _native.run_sweep(runs[:3], threads=2)
    pieces = _native.run_sweep(runs[2:3], threads=1) + _native.run_sweep(runs[:2], threads=1)
    def strip(rows: List[Dict[str, Any]]) -> List[Dict[str, Any]]:
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]

    assert strip(pieces) == strip([whole[2], whole[0], whole[1]])


def test_dask_batches_keep_the_runs_of_a_track_together() -> None:
    # SMALL: 2 speeds x 2 suspensions x 2 seeds, one track per (speed, seed) shared by the two
    # suspensions; the batches of the Dask backend hold whole tracks, every run once
    runs = _native.sweep_runs(SMALL)
    track = [
        (json.loads(r)["config"]["speed_m_s"], json.loads(r)["config"]["track"]["seed"]) for r in runs
    ]
    batches = _native.sweep_batches(runs, 2)
    assert len(batches) == 4
    assert sorted(i for batch in batches for i in batch) == list(range(8))
    for batch in batches:
        assert len({track[i] for i in batch}) == 1, (batches, track)
    assert [sorted(b) for b in _native.sweep_batches(runs, 8)] == [list(range(8))]
    with pytest.raises(ValueError, match="batch_size"):
        _native.sweep_batches(runs, 0)


def test_gain_and_current_axes_have_their_columns() -> None:
    table = mrtrain.sweep(
        {
            "base": {"duration_s": 6.0},
            "grid": {
                "currents_a": [0.0, 2.0],
                "gains": {"law": "nsv", "values": {"damping": [5e3, 20e3]}},
            },
        },
        progress=False,
    )
    assert list(table["suspension"]) == ["passive-on", "passive-on", "mr-nsv", "mr-nsv"]
    assert list(table.columns[6:9]) == ["current_a", "stiffness", "damping"]
    assert table["current_a"].iloc[:2].tolist() == [0.0, 2.0]
    assert table["current_a"].iloc[2:].isna().all()
    assert table["damping"].iloc[2:].tolist() == [5e3, 20e3]
    assert table["stiffness"].iloc[2:].tolist() == [-15e3, -15e3], "the preset's stiffness"
    # more current, more damper force
    assert table["damper_force_rms_n"].iloc[1] > table["damper_force_rms_n"].iloc[0]


def test_progress_counts_every_run_and_can_be_off(capsys: pytest.CaptureFixture[str]) -> None:
    runs = _native.sweep_runs({"base": {"duration_s": 6.0}, "grid": {"seeds": [1, 2, 3]}})
    calls: List[int] = []
    _native.run_sweep(runs, threads=2, progress=lambda: calls.append(1))
    assert len(calls) == 3
    mrtrain.sweep({"base": {"duration_s": 6.0}}, progress=True)
    assert "1/1" in capsys.readouterr().err, "a tqdm bar on stderr"
    mrtrain.sweep({"base": {"duration_s": 6.0}}, progress=False)
    assert capsys.readouterr().err == ""

    def fails() -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        _native.run_sweep(runs[:1], progress=fails)


def test_bad_input_is_named() -> None:
    with pytest.raises(ValueError, match="unknown suspension `skyhok`"):
        mrtrain.sweep({"grid": {"suspensions": ["skyhok"]}}, progress=False)
    with pytest.raises(ValueError, match="unknown field `speed`"):
        mrtrain.sweep({"grid": {"speed": [1.0]}}, progress=False)
    with pytest.raises(ValueError, match=r"sweep run 0 \(passive at -10 km/h.*speed_m_s"):
        mrtrain.sweep({"grid": {"speeds_kmh": [-10.0]}}, progress=False)
    with pytest.raises(ValueError, match="`backend`"):
        mrtrain.sweep(SMALL, backend="spark", progress=False)
    with pytest.raises(ValueError, match="`batch_size`"):
        mrtrain.sweep(SMALL, backend="dask", client="tcp://127.0.0.1:1", batch_size=0)
    with pytest.raises(ValueError, match="needs `client`"):
        mrtrain.sweep(SMALL, backend="dask")
    with pytest.raises(ValueError, match=r"`runs\[1\]` is not a sweep run description"):
        _native.run_sweep([_native.sweep_runs(None)[0], "{}"])
    with pytest.raises(ValueError, match="`threads` = 0"):
        _native.run_sweep(_native.sweep_runs(None), threads=0)


def test_the_cli_sweep_writes_the_same_table(cli: pathlib.Path, tmp_path: pathlib.Path) -> None:
    config = tmp_path / "sweep.toml"
    config.write_text(
        '[base]\nduration_s = 6.0\n[grid]\nsuspensions = ["passive", "nsf"]\nseeds = [3, 4]\n'
        'speeds_kmh = [250, 300]\n',
        encoding="utf-8",
    )
    done = subprocess.run(
        [str(cli), "sweep", "--config", str(config), "--quiet"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    from_cli = pandas.read_csv(io.StringIO(done.stdout))
    from_python = mrtrain.sweep(config, progress=False)
    numeric = [c for c in from_python.columns if c not in ("wall_time_s", "current_a", "stable")]
    pandas.testing.assert_frame_equal(
        from_cli[numeric], from_python[numeric], check_exact=True, check_dtype=False
    )


TUNE: Dict[str, Any] = dict(seeds=[1], duration_s=6.0, max_iterations=2, pareto_points=4)


def test_tune_finds_no_worse_gains_and_a_true_pareto_front(tmp_path: pathlib.Path) -> None:
    result = mrtrain.tune("skyhook", progress=False, **TUNE)
    def value(a: Dict[str, float]) -> float:
        return a["comfort"] + a["penalty"]

    assert value(result.best) <= value(result.start)
    assert list(result.best_gains) == ["damping"]
    assert 0.0 <= result.best_gains["damping"] <= 300e3
    assert result.history["best"].is_monotonic_decreasing
    assert result.history["best"].iloc[-1] == value(result.best)
    # the sweep: 4 points spanning the bounds, ends included
    assert result.pareto["damping"].tolist() == [0.0, 100e3, 200e3, 300e3]
    # the front flags are the non-dominated points (checked here by brute force)
    table = result.pareto
    for trade_off, flag in (("truck_lateral_ratio", "front_bogie"), ("peak_force_n", "front_force")):
        points = list(zip(table["comfort"], table[trade_off]))
        dominated = [
            any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in points) for p in points
        ]
        assert table[flag].tolist() == [not d for d in dominated], trade_off
    # more damping, more peak force
    assert table["peak_force_n"].is_monotonic_increasing
    figure = mrtrain.pareto_figure(result, tmp_path / "pareto.png")
    assert len(figure.axes) == 2
    assert (tmp_path / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_tune_matches_the_cli(cli: pathlib.Path, tmp_path: pathlib.Path) -> None:
    result = mrtrain.tune("skyhook", progress=False, **TUNE)
    done = subprocess.run(
        [
            str(cli), "tune", "--law", "skyhook", "--seeds", "1", "--duration", "6",
            "--max-iterations", "2", "--pareto-points", "4", "--json", "--quiet",
            "--out", str(tmp_path),
        ],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["best_gains"] == [result.best_gains["damping"]]
    assert report["history"] == result.report["history"]
    front = pandas.read_csv(tmp_path / "tune-skyhook-mr-nmv-pareto-force.csv")
    on_front = result.pareto[result.pareto["front_force"]].sort_values("comfort")
    assert front["damping"].tolist() == on_front["damping"].tolist()


def test_tune_bad_input_is_named() -> None:
    with pytest.raises(ValueError, match="`law`: unknown tuned law `lqr`"):
        mrtrain.tune("lqr", progress=False)
    with pytest.raises(ValueError, match=r"`speeds_kmh\[0\]`"):
        mrtrain.tune("skyhook", speeds_kmh=[0.0], progress=False)
    with pytest.raises(ValueError, match="`duration_s`"):
        mrtrain.tune("skyhook", duration_s=-1.0, progress=False)
