"""Running stability and the roller-rig grid from Python (docs/physics.md §9): the linear
critical speed is where the least-damped mode's damping ratio changes sign, and it matches the
CLI's; the rig grid has the shape of its speeds × currents."""

from __future__ import annotations

import json
import pathlib
import subprocess

import numpy as np
import pytest

import mrtrain


def test_critical_speed_is_where_the_least_damped_mode_turns_unstable(cli: pathlib.Path) -> None:
    speeds = list(range(100, 201, 10))
    result = mrtrain.stability(speeds)
    assert result["frequency_hz"].shape == (len(speeds), 3)
    zeta = result["damping_ratio"][:, 0]
    critical = result["critical_speed_kmh"]
    assert critical is not None and 100.0 < critical < 200.0
    speed = result["speed_kmh"]
    assert np.all(zeta[speed < critical - 0.1] > 0.0)
    assert np.all(zeta[speed > critical + 0.1] < 0.0)
    assert all(isinstance(name, str) for name in result["dominant"][0][0])
    assert result["root_locus"][0].shape[1] == 2
    cli = subprocess.run(
        [str(cli), "stability", "--speeds", "100:200:10", "--json"],
        check=True, capture_output=True, text=True,
    )
    assert json.loads(cli.stdout)["critical_speed_m_s"] * 3.6 == pytest.approx(critical, abs=1e-9)


def test_stability_refuses_bad_names_and_speeds() -> None:
    with pytest.raises(ValueError, match="vehicle"):
        mrtrain.stability([100.0], vehicle="ice3")
    with pytest.raises(ValueError, match="linear suspension"):
        mrtrain.stability([100.0], suspension="clipped-nsv")
    with pytest.raises(ValueError, match="speeds_kmh"):
        mrtrain.stability([200.0, 100.0])


def test_rig_grid_has_a_cell_per_speed_and_current() -> None:
    grid = mrtrain.rig([80.0, 160.0], [0.0, 1.0], duration_s=6.0, threads=2)
    assert grid["n_y"].shape == (2, 2) and grid["stable"].dtype == bool
    assert np.all(grid["body_wd_rms"] > 0.0)
    for row, best in zip(grid["n_y"], grid["best_current"]):
        assert best == grid["current_a"][int(np.nanargmin(row))]
    with pytest.raises(ValueError, match="spectrum"):
        mrtrain.rig([80.0], [0.0], spectrum="german_low")
    with pytest.raises(ValueError, match="backend"):
        mrtrain.rig([80.0], [0.0], backend="ray")


def test_the_rig_grid_is_its_sweep_rows() -> None:
    """The grid's cells are the rows of its runs (a sweep with the rig's measures): N_y the worse
    floor point's, the bogie percentile the worse truck's; rows of another grid are refused."""
    runs = mrtrain._native.rig_runs([120.0, 160.0], [0.0, 2.0], duration_s=6.0)
    rows = mrtrain._native.run_sweep(runs)
    assert [(r["speed_kmh"], r["current_a"], r["contact"]) for r in rows] == [
        (120.0, 0.0, "creep"), (120.0, 2.0, "creep"), (160.0, 0.0, "creep"), (160.0, 2.0, "creep")
    ]
    grid = mrtrain.rig([120.0, 160.0], [0.0, 2.0], duration_s=6.0, progress=False)
    for k, row in enumerate(rows):
        s, c = divmod(k, 2)
        assert grid["n_y"][s, c] == max(row["floor_n_y_1"], row["floor_n_y_2"])
        assert grid["body_wd_rms"][s, c] == row["body_lateral_wd_rms_m_s2"]
        bogie = max(row["truck_lateral_p95_1s_rms_1_m_s2"], row["truck_lateral_p95_1s_rms_2_m_s2"])
        assert grid["bogie_p95_1s_rms"][s, c] == bogie
    with pytest.raises(ValueError, match="rig cell 0"):
        mrtrain._native.rig_grid([120.0, 160.0], [0.0, 2.0], rows[1:] + rows[:1])


def test_a_dask_local_cluster_gives_exactly_the_local_rig_grid() -> None:
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is in the `dask` extra: pip install '.[dask]'"
    )
    speeds, currents = [120.0, 200.0], [0.0, 1.0, 2.0]
    local = mrtrain.rig(speeds, currents, duration_s=6.0, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        # batches of 4: uneven, and each speed's cells dealt to different workers
        on_dask = mrtrain.rig(
            speeds, currents, duration_s=6.0, backend="dask", client=client, batch_size=4,
            progress=False,
        )
    assert local.keys() == on_dask.keys()
    for name, value in local.items():
        np.testing.assert_array_equal(on_dask[name], value, err_msg=name, strict=True)
