"""hoptune.simulate against `hoptune simulate`: same summary, same time series."""
import csv
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import hoptune

PARAMS = "results/period_one_1ms/best_params.yaml"
# Differ from run to run (wall clock) or name the caller: left out of the comparison.
UNSTABLE_KEYS = {"command", "wall_time", "realtime_factor"}


def comparable(summary):
    return {k: v for k, v in summary.items() if k not in UNSTABLE_KEYS}


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory, hoptune_binary, source_dir):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run([hoptune_binary, "simulate", "--params", PARAMS, "--speed", "1.0",
                    "--duration", "2", "--quiet", "--out", str(out)],
                   check=True, cwd=source_dir, capture_output=True, text=True)
    with open(out / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    with open(out / "timeseries.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return summary, rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def py_run():
    return hoptune.simulate(duration=2, params=PARAMS, speed=1.0)


def test_summary_equals_cli_summary_json(cli_run, py_run):
    cli_summary, _, _ = cli_run
    summary = py_run["summary"]
    assert set(summary) == set(cli_summary)
    assert comparable(summary) == comparable(cli_summary)
    assert summary["command"][0] == "hoptune.simulate"
    assert summary["input"] == "fsm" and summary["desired_speed"] == 1.0
    assert len(summary["per_hop"]) > 0


def test_columns_match_timeseries_csv(cli_run, py_run):
    _, header, table = cli_run
    columns = [k for k in py_run if k != "summary"]
    assert columns == header
    for i, name in enumerate(header):
        # The CSV holds 10 significant digits (run_output.cc).
        np.testing.assert_allclose(py_run[name], table[:, i], rtol=1e-9, atol=1e-12,
                                   err_msg=name)


def test_arrays_have_one_length_and_time_increases(py_run):
    lengths = {name: len(a) for name, a in py_run.items() if name != "summary"}
    assert len(set(lengths.values())) == 1, lengths
    t = py_run["t"]
    assert t.dtype == np.float64 and len(t) > 100
    assert np.all(np.diff(t) > 0)
    assert t[-1] == pytest.approx(py_run["summary"]["duration"], abs=1e-3)


def test_params_as_dict_runs_the_same_gait(py_run):
    params = hoptune.read_params(PARAMS)
    assert params["k_p"] == pytest.approx(0.006664130068822455, rel=0, abs=0)
    run = hoptune.simulate(duration=2, params=params, speed=1.0)
    assert run["summary"]["params_file"] == "params (dict)"
    np.testing.assert_array_equal(run["x"], py_run["x"])


def test_open_loop_drop_without_params():
    run = hoptune.simulate(duration=0.2)
    assert run["summary"]["input"] == "zero"
    assert np.all(run["i1"] == 0)


def test_bad_params_file_raises_value_error_naming_it(tmp_path):
    bad = tmp_path / "bad_params.yaml"
    text = (hoptune._hoptune.resolve_data_path(PARAMS))
    with open(text, encoding="utf-8") as f:
        lines = [("k_p: 5" if line.startswith("k_p:") else line.rstrip("\n")) for line in f]
    bad.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(ValueError) as e:
        hoptune.simulate(duration=0.1, params=bad)
    message = str(e.value)
    assert str(bad) in message and "'k_p'" in message and "[0, 1]" in message, message


def test_missing_params_file_raises_value_error_naming_it(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(ValueError, match="nowhere.yaml"):
        hoptune.simulate(duration=0.1, params=missing)


@pytest.mark.parametrize("params, match", [
    ({"k_p": 0.01}, "missing|required"),
    ({**{}, "no_such_key": 1.0}, "no_such_key"),
    ({"k_p": "fast"}, "'k_p'.*not a number"),
])
def test_bad_params_dict_raises_value_error(params, match):
    if "no_such_key" in params:
        params = {**hoptune.read_params(PARAMS), **params}
    with pytest.raises(ValueError, match=match):
        hoptune.simulate(duration=0.1, params=params)


@pytest.mark.parametrize("kwargs, match", [
    ({"duration": float("nan")}, r"duration: nan is not a number in \[0, 3600\] s"),
    ({"duration": -1}, "duration"),
    ({"speed": 9.0}, r"'xdot_d' = 9 is outside the valid range \[-3, 3\] m/s"),
    ({"scenario": "studies/characteristic/passive_drop.yaml", "duration": 1},
     "duration is set by the scenario file"),
    ({"model": "no/such/model.yaml"}, "no/such/model.yaml"),
    ({"initial": "standing", "drop_height": 0.2}, "drop_height needs initial='drop'"),
])
def test_bad_options_raise_value_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        hoptune.simulate(**kwargs)


def test_simulation_releases_the_gil():
    """While a run is in C++, another Python thread keeps running."""
    done = threading.Event()
    ticks = 0

    def run():
        hoptune.simulate(duration=5.0, params=PARAMS)
        done.set()

    worker = threading.Thread(target=run)
    start = time.monotonic()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.002)
    worker.join()
    elapsed = time.monotonic() - start
    # A 5 s run takes about 0.5 s or more (realtime factor about 10). Holding
    # the GIL, the loop above could tick once or twice while it ran; free, it
    # ticks about every 2 ms (a quarter of that rate is asked, for a loaded
    # machine).
    assert ticks >= 10 and ticks > 0.25 * elapsed / 0.002, (ticks, elapsed)


def test_out_writes_the_same_files(tmp_path, py_run):
    run = hoptune.simulate(duration=2, params=PARAMS, speed=1.0, out=tmp_path)
    with open(tmp_path / "summary.json", encoding="utf-8") as f:
        assert json.load(f) == run["summary"]
    assert comparable(run["summary"]) == comparable(py_run["summary"])
