"""The vehicle simulators from Python: bit-identical to the Rust CLI, measured-track arrays equal
to the same track read from CSV, batches equal single runs, the quarter car's docs/physics.md §4 numbers,
the result API against NumPy, and every bad input a ValueError/TypeError naming the field."""

from __future__ import annotations

import json
import pathlib
import subprocess
from typing import Any, Callable, Dict

import numpy as np
import pytest

import mrtrain
from conftest import argument_named

# Short runs keep the suite fast; 6 s gives one 5 s comfort window.
SHORT = 2.0


def cli_json(cli: pathlib.Path, *arguments: str) -> Dict[str, Any]:
    done = subprocess.run(
        [str(cli), *arguments, "--json"], capture_output=True, text=True, check=True
    )
    parsed: Dict[str, Any] = json.loads(done.stdout)
    return parsed


# --- identical to the Rust CLI -------------------------------------------------------------------


def test_simulate_equals_cli_summary_and_config(cli: pathlib.Path) -> None:
    reference = cli_json(cli, "simulate", "--suspension", "nsf", "--duration", "3")
    result = mrtrain.simulate_vehicle("nsf", duration_s=3)
    assert result.summary == reference["summary"]  # every number, bit for bit
    assert result.config == reference["config"]
    assert result.summary["floor_comfort"] is None  # 3 s < one 5 s window


def test_simulate_with_comfort_and_options_equals_cli(cli: pathlib.Path) -> None:
    reference = cli_json(
        cli, "simulate", "--suspension", "clipped-nsv", "--duration", "6", "--speed", "250",
        "--seed", "4", "--spectrum", "chinese",
    )
    result = mrtrain.simulate_vehicle(
        "clipped-nsv", duration_s=6, speed_kmh=250, seed=4, spectrum="chinese"
    )
    assert result.summary == reference["summary"]
    assert result.summary["floor_comfort"][0]["windows"] == 1
    leading, trailing = result.comfort()
    assert leading.n_y == reference["summary"]["floor_comfort"][0]["n_y"]
    assert trailing.sperling_wz == reference["summary"]["floor_comfort"][1]["sperling_wz"]


def test_toml_config_file_equals_cli(cli: pathlib.Path, tmp_path: pathlib.Path) -> None:
    config = tmp_path / "run.toml"
    config.write_text(
        'duration_s = 2.5\nspeed_m_s = 70.0\n[suspension]\nkind = "mr"\n'
        "[suspension.controller.law.nsv]\nstiffness = -20000.0\ndamping = 12000.0\n"
        '[track]\nkind = "random"\nspectrum = "german-high"\nseed = 9\n'
    )
    reference = cli_json(cli, "simulate", "--config", str(config))
    for given in (config, str(config), config.read_text()):
        assert mrtrain.simulate_vehicle(config=given).summary == reference["summary"]


@pytest.mark.parametrize("law", ["passive", "active-skyhook", "nsf", "active-nsv-300"])
def test_quarter_car_equals_cli(cli: pathlib.Path, law: str) -> None:
    reference = cli_json(cli, "quarter-car", "--law", law)
    result = mrtrain.simulate_quarter_car(law)
    assert result.max_displacement == reference["max_displacement_m"]
    assert result.max_acceleration == reference["max_acceleration_m_s2"]


# --- measured tracks, batches, configurations ------------------------------------------------------


def measured_track() -> tuple:
    """A 'measured' track: seeded random rails on an uneven grid, 1.1 km, a few mm."""
    rng = np.random.default_rng(7)
    distance = np.cumsum(rng.uniform(0.1, 0.4, 4400))
    alignment = np.convolve(rng.normal(0, 1e-3, distance.size), np.ones(25) / 5, "same")
    gauge = 2e-4 * np.sin(distance / 13.0)
    return distance, alignment + gauge / 2, alignment - gauge / 2


def test_measured_arrays_equal_the_same_track_from_csv(tmp_path: pathlib.Path) -> None:
    distance, left, right = measured_track()
    csv = tmp_path / "track.csv"
    rows = "\n".join(f"{d!r},{a!r},{b!r}" for d, a, b in zip(*(x.tolist() for x in (distance, left, right))))
    csv.write_text("distance_m,left_m,right_m\n" + rows + "\n")
    options = dict(duration_s=SHORT, speed_kmh=300)
    arrays = mrtrain.simulate_vehicle("nsf", track=(distance, left, right), **options)
    from_csv = mrtrain.simulate_vehicle(
        "nsf", config={"track": {"kind": "measured", "path": str(csv)}}, **options
    )
    assert arrays.summary == from_csv.summary
    for name in arrays.keys():
        np.testing.assert_array_equal(arrays[name], from_csv[name], err_msg=name)
    assert arrays.config["track"] == {
        "kind": "arrays", "samples": distance.size, "start_m": distance[0], "end_m": distance[-1],
    }
    # float32 and list inputs are converted, not refused
    as_lists = mrtrain.simulate_vehicle(
        "nsf", track=(list(distance), left.tolist(), right.tolist()), **options
    )
    assert as_lists.summary == arrays.summary


def test_batch_equals_single_runs_on_any_thread_count() -> None:
    suspensions = ["passive", "clipped-nsv", mrtrain.Controller.nsf(stiffness=-20e3)]
    rows = mrtrain.compare(suspensions, seeds=[1, 2], duration_s=SHORT, threads=2)
    assert [(r["suspension"], r["seed"]) for r in rows] == [
        ("passive", 1), ("clipped-nsv", 1), ("mr-nsf", 1),
        ("passive", 2), ("clipped-nsv", 2), ("mr-nsf", 2),
    ]
    for row in rows:
        index = ["passive", "clipped-nsv", "mr-nsf"].index(row["suspension"])
        single = mrtrain.simulate_vehicle(suspensions[index], seed=row["seed"], duration_s=SHORT)
        assert row["summary"] == single.summary
        assert row["wall_time_s"] > 0
    sequential = mrtrain.compare(suspensions, seeds=[1, 2], duration_s=SHORT, threads=1)
    assert [r["summary"] for r in sequential] == [r["summary"] for r in rows]
    # seeds really change the track; without seeds the configured track (seed 1) is used
    assert rows[0]["summary"] != rows[3]["summary"]
    default = mrtrain.compare(["passive"], duration_s=SHORT)
    assert default[0]["seed"] is None and default[0]["summary"] == rows[0]["summary"]


@pytest.mark.parametrize(
    ("name", "call"),
    [
        ("compare", lambda **kw: mrtrain.compare(["passive", "skyhook"], duration_s=0.5, **kw)),
        ("rig", lambda **kw: mrtrain.rig([200.0], [0.0, 1.0], duration_s=0.5, **kw)),
    ],
    ids=["compare", "rig"],
)
def test_batches_show_a_progress_bar_unless_told_not_to(
    name: str, call: Callable[..., Any], capsys: pytest.CaptureFixture[str]
) -> None:
    """compare and rig show a tqdm bar of their two runs on stderr by default, nothing with
    progress=False."""
    call(progress=False)
    assert capsys.readouterr().err == ""
    call()
    bar = capsys.readouterr().err
    assert f"{name}: 100%" in bar and "2/2" in bar, bar


def test_controller_object_equals_the_preset_it_configures() -> None:
    # Controller.nsf() has the crate's default gains, as the `nsf` preset.
    by_object = mrtrain.simulate_vehicle(mrtrain.Controller.nsf(), duration_s=SHORT)
    by_name = mrtrain.simulate_vehicle("nsf", duration_s=SHORT)
    assert by_object.summary == by_name.summary
    assert by_object.suspension == "mr-nsf" and by_name.suspension == "nsf"


def test_config_dict_round_trips_and_equals_toml_text() -> None:
    first = mrtrain.simulate_vehicle("clipped-nsv", duration_s=SHORT, speed_m_s=60.0, seed=3)
    again = mrtrain.simulate_vehicle(config=first.config)
    assert again.summary == first.summary
    toml_text = 'duration_s = 2.0\nspeed_m_s = 60.0\n[track]\nkind = "random"\nseed = 3\n'
    text = mrtrain.simulate_vehicle("clipped-nsv", config=toml_text)
    assert text.summary == first.summary
    # a dict with NumPy scalars is accepted like plain numbers
    numpy_dict = {"duration_s": np.float64(2.0), "speed_m_s": np.int64(60),
                  "track": {"kind": "random", "seed": np.uint8(3)}}
    assert mrtrain.simulate_vehicle("clipped-nsv", config=numpy_dict).summary == first.summary


def test_keyword_overrides_apply_over_the_config() -> None:
    result = mrtrain.simulate_vehicle(
        config={"duration_s": 9.0, "speed_m_s": 10.0}, duration_s=1.0, speed_kmh=180, dt_s=5e-4
    )
    config = result.config
    assert config["duration_s"] == 1.0 and config["speed_m_s"] == 50.0
    assert config["dt_s"] == 5e-4 and config["control_period_s"] == 5e-4
    assert result.samples == 2000 and result.fs == 2000.0
    assert result.suspension == "passive"


# --- the result object against NumPy --------------------------------------------------------------


@pytest.fixture(scope="module")
def run() -> mrtrain.VehicleResult:
    return mrtrain.simulate_vehicle("nsf", duration_s=6.0)


def test_columns_time_and_arrays(run: mrtrain.VehicleResult) -> None:
    columns = run.columns
    assert list(columns) == run.keys() and len(columns) == 61
    assert columns["rail_left_w1"] == columns["rail_right_w4"] == "m"
    assert columns["t"] == "s" and columns["a_y_c"] == "m/s^2"
    assert columns["phi_c"] == "rad" and columns["ll_force"] == "N" and columns["ll_current"] == "A"
    np.testing.assert_array_equal(run.time, np.arange(6000) * 1e-3)
    assert "a_y_c" in run and "nonsense" not in run
    table = run.to_dict()
    assert set(table) == set(columns)
    assert all(a.dtype == np.float64 and a.shape == (6000,) for a in table.values())
    np.testing.assert_array_equal(table["a_y_c"], run["a_y_c"])
    # the summary's statistics are those of the columns
    summary = run.summary
    assert run.rms("a_y_c") == pytest.approx(np.sqrt(np.mean(run["a_y_c"] ** 2)), rel=1e-12)
    assert summary["body_lateral_rms"] == run.rms("a_y_c")
    assert summary["body_lateral_max"] == np.max(np.abs(run["a_y_c"]))
    np.testing.assert_allclose(summary["damper_current_mean"][0], np.mean(run["ll_current"]))


def test_amplitude_spectrum_equals_numpy_fft(run: mrtrain.VehicleResult) -> None:
    x = run["a_y_c"]
    frequency, amplitude = run.amplitude_spectrum("a_y_c")
    spectrum = np.abs(np.fft.rfft(x - x.mean())) / x.size
    spectrum[1:-1] *= 2  # even length: the last bin is Nyquist
    np.testing.assert_allclose(amplitude, spectrum, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(frequency, np.fft.rfftfreq(x.size, d=1e-3), rtol=1e-12)


def test_comfort_equals_the_comfort_functions(run: mrtrain.VehicleResult) -> None:
    leading, trailing = run.comfort()
    for point, floor, name in ((leading, 0, "floor_leading_ay"), (trailing, 1, "floor_trailing_ay")):
        lateral = mrtrain.lateral_comfort(run[name], run.fs)
        assert point.n_y == lateral.n_y == 6 * lateral.a_yp95
        assert point.rating == lateral.rating
        assert point.sperling_wz == mrtrain.sperling(run[name], run.fs, "lateral").wz
        assert point.n_y == run.summary["floor_comfort"][floor]["n_y"]
    assert (leading.point, trailing.point) == ("leading", "trailing")


def test_csv_and_mcap_files(run: mrtrain.VehicleResult, tmp_path: pathlib.Path) -> None:
    run.write_csv(tmp_path / "run.csv")
    header = (tmp_path / "run.csv").read_text().split("\n", 1)[0].split(",")
    assert header[0] == "t [s]" and header[1] == "y_c [m]" and len(header) == 61
    data = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    assert data.shape == (6000, 61)
    np.testing.assert_allclose(data[:, header.index("a_y_c [m/s^2]")], run["a_y_c"], rtol=1e-8)
    mcap = pytest.importorskip("mcap.reader")
    written = run.write_mcap(tmp_path / "run.mcap")
    with open(tmp_path / "run.mcap", "rb") as stream:
        reader = mcap.make_reader(stream)
        topics = {channel.topic for channel in reader.get_summary().channels.values()}
        count = sum(1 for _ in reader.iter_messages())
    groups = ("carbody", "trucks", "wheelsets", "floor", "dampers", "rails")
    assert topics == {f"/nsf/{g}" for g in groups}
    assert written == count == 6 * 6000


# --- quarter car (docs/physics.md §4) -------------------------------------------------------------------------


def reduction(law: str) -> tuple:
    passive = mrtrain.simulate_quarter_car("passive")
    result = mrtrain.simulate_quarter_car(law)
    return (
        100 * (1 - result.max_displacement / passive.max_displacement),
        100 * (1 - result.max_acceleration / passive.max_acceleration),
    )


@pytest.mark.parametrize(
    "law, thesis",
    [("active-skyhook", (25.0, 26.0)), ("active-nsv-300", (52.0, 52.0))],
)
def test_quarter_car_ideal_reductions_match_spec(law: str, thesis: tuple) -> None:
    displacement, acceleration = reduction(law)
    assert displacement == pytest.approx(thesis[0], abs=5.0)
    assert acceleration == pytest.approx(thesis[1], abs=5.0)


def steady_amplitude(stiffness: float, damping: "np.ndarray") -> float:
    """|x_s| (m) of the linear quarter car (docs/physics.md §4) in steady state under x_t = 10 mm sin(2π 2 t):
    `q = (K − ω²M + iωC)⁻¹ [0, k_p + iω c_p] A` with the suspension stiffness `stiffness` (N/m)
    and the damping matrix `damping` (N·s/m) of the suspension force law."""
    plant = mrtrain.simulate_quarter_car(duration_s=0.01, steady_window_s=0.01).config["plant"]
    m_s, m_u = plant["sprung_mass"], plant["unsprung_mass"]
    k_p, c_p = plant["primary_stiffness"], plant["primary_damping"]
    omega, amplitude = 2 * np.pi * 2.0, 0.01
    mass = np.diag([m_s, m_u])
    k = np.array([[stiffness, -stiffness], [-stiffness, stiffness + k_p]])
    c = damping + np.array([[0.0, 0.0], [0.0, c_p]])
    q = np.linalg.solve(k - omega**2 * mass + 1j * omega * c, np.array([0, k_p + 1j * omega * c_p]))
    return float(abs(q[0]) * amplitude)


@pytest.mark.parametrize(
    "law, stiffness, damping",
    [
        # passive viscous c_s (f = c_s (ẋ_s − ẋ_u)), skyhook (f = c_sh ẋ_s), ideal NSV
        # (f = k (x_s − x_u) + c (ẋ_s − ẋ_u)) with the thesis's gains
        ("passive", 5e5, [[10e3, -10e3], [-10e3, 10e3]]),
        ("active-skyhook", 5e5, [[50e3, 0.0], [-50e3, 0.0]]),
        ("active-nsv", 5e5 - 140e3, [[18e3, -18e3], [-18e3, 18e3]]),
        ("active-nsv-300", 5e5 - 300e3, [[18e3, -18e3], [-18e3, 18e3]]),
    ],
)
def test_quarter_car_steady_state_equals_the_linear_frequency_response(
    law: str, stiffness: float, damping: list
) -> None:
    # 40 s lets the lightly damped passive transient (ζ ≈ 0.09) die out; the maxima over the last
    # 2 s at 1 ms then equal the analytic amplitude to RK4 and sampling accuracy.
    result = mrtrain.simulate_quarter_car(law, duration_s=40.0)
    amplitude = steady_amplitude(stiffness, np.array(damping))
    assert result.max_displacement == pytest.approx(amplitude, rel=1e-3)
    assert result.max_acceleration == pytest.approx((2 * np.pi * 2.0) ** 2 * amplitude, rel=1e-3)


def test_quarter_car_nsv_140_represents_skyhook() -> None:
    # docs/physics.md §4: NSV −140 kN/m, 18 kN·s/m "fully represents skyhook".
    nsv, skyhook = reduction("active-nsv"), reduction("active-skyhook")
    assert nsv == pytest.approx(skyhook, abs=2.0)


def test_quarter_car_result_arrays_and_overrides() -> None:
    result = mrtrain.simulate_quarter_car(
        "nsf", duration_s=4.0, track_amplitude_m=0.005, plant={"sprung_mass": 6000.0}
    )
    assert result.law == "nsf"
    assert result.config["plant"]["sprung_mass"] == 6000.0
    assert result.config["plant"]["suspension_stiffness"] == 5e5  # the rest keeps its defaults
    arrays = result.to_dict()
    assert set(arrays) == {
        "time", "sprung_displacement", "sprung_acceleration", "relative_displacement",
        "relative_velocity", "force", "desired_force", "current",
    }
    assert all(a.shape == (4000,) for a in arrays.values())
    np.testing.assert_array_equal(result.time, np.arange(4000) * 1e-3)
    assert np.all((result.current >= 0) & (result.current <= 2.0))
    # steady state: the maximum over the last 2 s (about the static equilibrium −f0/k_s)
    rest = -(-258.9) / 5e5
    window = result.time >= 2.0 - 1e-9
    assert result.max_acceleration == np.max(np.abs(result.sprung_acceleration[window]))
    np.testing.assert_allclose(
        result.max_displacement, np.max(np.abs(result.sprung_displacement[window] - rest)),
        rtol=1e-12,
    )


# --- errors name the field --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, error, name",
    [
        ({"duration_s": -1.0}, ValueError, "duration_s"),
        ({"speed_kmh": float("nan")}, ValueError, "speed_kmh"),
        ({"speed_kmh": 300, "speed_m_s": 80}, ValueError, "speed_m_s"),
        ({"dt_s": 0.5}, ValueError, "dt_s"),
        ({"duration_s": 1e5}, ValueError, "duration_s"),
        ({"suspension": "bogus"}, ValueError, "suspension"),
        ({"suspension": 3}, TypeError, "suspension"),
        ({"suspension": {"kind": "mr", "controler": {}}}, ValueError, "suspension"),
        ({"spectrum": "italian"}, ValueError, "spectrum"),
        ({"config": {"sed": 1}}, ValueError, "config"),
        ({"config": {"track": {"kind": "random", "sed": 1}}}, ValueError, "config"),
        ({"config": {"duration_s": "long"}}, ValueError, "config"),
        ({"config": {"duration_s": object()}}, TypeError, "config.duration_s"),
        ({"config": 3.5}, TypeError, "config"),
        ({"config": "/nonexistent/run.toml"}, ValueError, "config"),
        ({"config": {"damper": {"stiffness": -1.0}}}, ValueError, "stiffness"),
        ({"track": {"kind": "ideal"}, "seed": 3}, ValueError, "seed"),
        ({"track": "ideal"}, TypeError, "track"),
        ({"track": (np.arange(3.0), np.zeros(3))}, ValueError, "track"),
        ({"track": (np.arange(3.0), np.zeros(3), np.zeros(4))}, ValueError, "track"),
        ({"track": (np.arange(3.0), np.array([0, np.nan, 0]), np.zeros(3))}, ValueError, "track[1]"),
        ({"track": (np.zeros((2, 3)), np.zeros(3), np.zeros(3))}, ValueError, "track[0]"),
        ({"track": (np.arange(3.0), np.zeros(3, complex), np.zeros(3))}, TypeError, "track[1]"),
        ({"track": (np.array([0.0, 2.0, 1.0]), np.zeros(3), np.zeros(3))}, ValueError, "distance"),
        ({"track": (np.arange(3.0), np.zeros(3), np.zeros(3)), "seed": 2}, ValueError, "seed"),
        ({"seed": -1}, ValueError, "seed"),
        ({"seed": 2**64}, ValueError, "seed"),
        ({"seed": 1.5}, TypeError, "seed"),
        ({"seed": True}, TypeError, "seed"),
    ],
)
def test_bad_vehicle_input_names_the_field(kwargs: Dict[str, Any], error: type, name: str) -> None:
    options = {"duration_s": 0.5, **kwargs}
    with pytest.raises(error) as caught:
        mrtrain.simulate_vehicle(**options)
    assert argument_named(caught.value, name) or name in str(caught.value), str(caught.value)


def test_bad_config_values_name_the_field() -> None:
    with pytest.raises(ValueError, match="stiffness"):
        mrtrain.simulate_vehicle(config={"damper": {"stiffness": -1.0}}, duration_s=0.5)
    with pytest.raises(ValueError, match="law.stiffness"):
        mrtrain.simulate_vehicle(
            {"kind": "mr", "controller": {"law": {"nsv": {"stiffness": 5.0}}}}, duration_s=0.5
        )
    with pytest.raises(ValueError, match="sed"):
        mrtrain.simulate_vehicle(config={"track": {"kind": "random", "sed": 1}})
    with pytest.raises(ValueError, match="sensor_noise.force_n"):
        mrtrain.simulate_vehicle(config={"sensor_noise": {"force_n": -1.0}}, duration_s=0.5)
    for bias in [{"force_n": float("nan")}, {"acceleration_m_s2": [0.1, 0.1, float("inf"), 0.1]},
                 {"displacement_m": [1e-3, 1e-3, 1e-3]}]:
        field = next(iter(bias))
        with pytest.raises(ValueError, match=f"sensor_bias.{field}"):
            mrtrain.simulate_vehicle(config={"sensor_bias": bias}, duration_s=0.5)
    with pytest.raises(ValueError, match="sensor_bias.velocity_m_s"):
        mrtrain.simulate_quarter_car(
            "skyhook", config={"sensor_bias": {"velocity_m_s": [0.01] * 4}}, duration_s=1.0,
            steady_window_s=0.5,
        )


def test_sensor_bias_is_set_in_the_config_dict_like_the_noise() -> None:
    """A `sensor_bias` table beside `sensor_noise`: a zero bias (per damper) is the run without
    one, an LVDT bias on clipped NSV changes its currents, and the bias is in the run's config."""
    quiet = mrtrain.simulate_vehicle("clipped-nsv", duration_s=SHORT)
    zero = mrtrain.simulate_vehicle(
        "clipped-nsv", duration_s=SHORT, config={"sensor_bias": {"displacement_m": [0.0] * 4}}
    )
    np.testing.assert_array_equal(zero["ll_current"], quiet["ll_current"])
    assert "sensor_bias" not in quiet.config
    bias = {"displacement_m": [2e-3, 2e-3, -2e-3, -2e-3], "force_n": 50.0}
    biased = mrtrain.simulate_vehicle("clipped-nsv", duration_s=SHORT, config={"sensor_bias": bias})
    assert biased.config["sensor_bias"]["displacement_m"] == bias["displacement_m"]
    assert biased.config["sensor_bias"]["force_n"] == 50.0
    assert not np.array_equal(biased["ll_current"], quiet["ll_current"])
    assert not np.array_equal(biased["ll_current"], biased["tl_current"])


def test_bad_batch_and_result_requests() -> None:
    with pytest.raises(ValueError, match="seeds"):
        mrtrain.compare(["passive"], seeds=[])
    with pytest.raises(ValueError, match="threads"):
        mrtrain.compare(["passive"], duration_s=0.5, threads=0)
    with pytest.raises(ValueError, match="threads"):
        mrtrain.compare(["passive"], duration_s=0.5, threads=-2)
    with pytest.raises(ValueError, match=r"seeds\[1\]"):
        mrtrain.compare(["passive"], seeds=[1, -1], duration_s=0.5)
    with pytest.raises(TypeError, match="seeds"):
        mrtrain.compare(["passive"], seeds=3, duration_s=0.5)
    # any iterable of integers, NumPy's included
    assert len(mrtrain.compare(["passive"], seeds=np.arange(1, 3), duration_s=0.1)) == 2
    with pytest.raises(TypeError, match="suspensions"):
        mrtrain.compare("passive", duration_s=0.5)
    with pytest.raises(ValueError, match=r"suspensions\[1\]"):
        mrtrain.compare(["passive", "bogus"], duration_s=0.5)
    with pytest.raises(ValueError, match="seeds"):
        mrtrain.compare(["passive"], seeds=[1], track={"kind": "ideal"}, duration_s=0.5)
    short = mrtrain.simulate_vehicle(duration_s=0.5)
    with pytest.raises(KeyError, match="nonsense"):
        short["nonsense"]
    with pytest.raises(KeyError):
        short.rms("nonsense")
    with pytest.raises(ValueError, match="5 s window"):
        short.comfort()
    with pytest.raises(OSError):
        short.write_csv("/nonexistent/dir/run.csv")


def test_bad_quarter_car_input_names_the_field() -> None:
    with pytest.raises(ValueError, match="foo"):
        mrtrain.simulate_quarter_car(foo=3)
    with pytest.raises(ValueError, match="sprung_mass"):
        mrtrain.simulate_quarter_car(plant={"sprung_mass": -1.0})
    with pytest.raises(ValueError, match="track_frequency_hz"):
        mrtrain.simulate_quarter_car(track_frequency_hz=0.0)
    with pytest.raises(ValueError, match="law"):
        mrtrain.simulate_quarter_car("bogus")
    with pytest.raises(ValueError, match="law"):
        mrtrain.simulate_quarter_car({"kind": "active", "law": "passive_off"})
    with pytest.raises(TypeError, match="overrides.duration_s"):
        mrtrain.simulate_quarter_car(duration_s=[object()])


def test_presets_are_listed() -> None:
    presets = mrtrain.suspension_presets()
    assert presets[:5] == ["passive", "passive-off", "passive-on", "clipped-nsv", "nsf"]
    for name in presets:
        assert mrtrain.simulate_vehicle(name, duration_s=0.05).samples == 50


def test_the_sampled_track_drives_the_same_run() -> None:
    """`mrtrain.track` gives the track a run uses; passed back as measured rails it drives the same
    run (the 0.1 m resampling changes the car-body RMS by well under 1 %)."""
    rails = mrtrain.track(seed=3, duration_s=6.0)
    assert rails["distance_m"][0] == 0.0 and rails["distance_m"][-1] >= 300 / 3.6 * 6.0 + 20.0
    assert rails["left_m"].shape == rails["right_m"].shape == rails["distance_m"].shape
    random = mrtrain.simulate_vehicle("passive", seed=3, duration_s=6.0)
    measured = mrtrain.simulate_vehicle(
        "passive", duration_s=6.0, track=(rails["distance_m"], rails["left_m"], rails["right_m"])
    )
    ratio = measured.rms("a_y_c") / random.rms("a_y_c")
    assert abs(ratio - 1.0) < 0.01, ratio
    with pytest.raises(ValueError, match="step"):
        mrtrain.track(step=0.0)


def _interrupt_soon_after_start(call: str, setup: str = "") -> None:
    """Runs `call` in a child interpreter (after `setup`, e.g. the imports the call would make),
    sends SIGINT 0.2 s after it started and checks that it ended with KeyboardInterrupt within
    3 s (the run itself stops within a millisecond; the bound leaves room for the interpreter's
    exit on a loaded host). The child installs Python's own SIGINT handler first: a shell that
    starts the suite in the background (`nohup … &`) hands it SIGINT ignored, and Python then
    keeps it ignored, which is not the Ctrl-C this test is about."""
    import signal
    import subprocess
    import sys
    import time

    script = (
        "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"import mrtrain\n{setup}\nprint('started', flush=True)\n{call}\n"
        "print('finished', flush=True)\n"
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "started"
    time.sleep(0.2)
    child.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        stdout, stderr = child.communicate(timeout=20.0)
    finally:
        child.kill()
    assert time.monotonic() - sent < 3.0, f"{call} went on after Ctrl-C"
    assert "finished" not in stdout, f"{call} finished before the signal: make it longer"
    assert "KeyboardInterrupt" in stderr, stderr


def test_ctrl_c_interrupts_a_long_run_promptly() -> None:
    """A 600 s run (0.8–1 s of work on the fastest host seen, 20 s on the slowest) stops promptly
    on SIGINT with KeyboardInterrupt (it used to ignore Ctrl-C until the end of the run)."""
    _interrupt_soon_after_start("mrtrain.simulate_vehicle('clipped-nsv', duration_s=600.0)")


def _has(module: str) -> bool:
    import importlib.util

    return importlib.util.find_spec(module) is not None


NEEDS_PANDAS = pytest.mark.skipif(
    not _has("pandas"), reason="pandas is in the `sweep` extra: pip install '.[sweep]'"
)


@pytest.mark.parametrize(
    ("call", "setup"),
    [
        pytest.param(
            "mrtrain.compare(['passive', 'clipped-nsv', 'nsf', 'skyhook'], duration_s=600.0)",
            "import tqdm",
            id="compare",  # four 600 s runs, 1.6-80 s of work on two cores
        ),
        pytest.param(
            "mrtrain.rig([250.0, 300.0], [0.0, 1.0], duration_s=600.0)",
            "import tqdm",
            id="rig",  # four 600 s cells with the creep contact
        ),
        pytest.param(
            "mrtrain.sweep({'base': {'duration_s': 600.0}, 'grid': {'seeds': [1, 2, 3, 4]}})",
            "import pandas, tqdm",
            marks=NEEDS_PANDAS,
            id="sweep",  # four 600 s runs
        ),
        pytest.param(
            "mrtrain.tune('skyhook', seeds=[1, 2], duration_s=600.0)",
            "import pandas, tqdm",
            marks=NEEDS_PANDAS,
            id="tune",  # the passive references alone are two 600 s runs
        ),
    ],
)
def test_ctrl_c_interrupts_a_batch_promptly(call: str, setup: str) -> None:
    """A batch of runs (compare, the rig grid, a local sweep, a tuning; each many seconds of
    work on two cores) stops promptly on SIGINT with KeyboardInterrupt: the runs on the worker
    threads are told to stop (before, only compare's were; the others ran to their end). The
    imports the call makes are done before the clock starts, and the progress bars are on: the
    workers take the GIL for them while the calling thread polls for the signal."""
    _interrupt_soon_after_start(call, setup)
