"""hoptune.load_study on the committed results."""
import csv
import json
import re

import numpy as np
import pytest

import hoptune


def read_yaml_numbers(path):
    """key: number lines of a parameter file, read here without the module."""
    values = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^([a-z_0-9]+):\s*([^#\s]+)", line)
            if m:
                values[m.group(1)] = float(m.group(2))
    return values


@pytest.mark.parametrize("folder", ["results/period_one_1ms", "results/gait_library_period_one/v_1.00"])
def test_best_params_equal_best_params_yaml(source_dir, folder):
    study = hoptune.load_study(folder)
    expected = read_yaml_numbers(source_dir / folder / "best_params.yaml")
    assert study["best_params"] == expected
    assert study["summary"]["best_params"] == expected


def test_study_settings_summary_history_and_stability(source_dir):
    folder = source_dir / "results/period_one_1ms"
    study = hoptune.load_study(folder)
    settings = study["study"]
    assert settings["name"] == "period_one_1ms"
    assert settings["stability"]["method"] == "regression"
    assert settings["scenario"]["speeds"] == [1]
    with open(folder / "summary.json", encoding="utf-8") as f:
        assert study["summary"] == json.load(f)
    with open(folder / "history.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    history = study["history"]
    assert list(history) == rows[0]
    assert len(history["eval"]) == len(rows) - 1
    np.testing.assert_array_equal(history["eval"], np.arange(1, len(rows)))
    assert isinstance(history["reason"], list)
    with open(folder / "stability" / "stability.json", encoding="utf-8") as f:
        assert study["stability"] == json.load(f)


def test_a_speed_folder_takes_the_library_study():
    study = hoptune.load_study("results/gait_library_period_one/v_1.00")
    assert study["study"]["name"] == "gait_library_period_one"
    assert study["study_file"].endswith("gait_library_period_one/study.yaml")


def test_a_folder_without_a_study_raises(tmp_path):
    with pytest.raises(RuntimeError, match="no study.yaml here or one level up"):
        hoptune.load_study(tmp_path)
