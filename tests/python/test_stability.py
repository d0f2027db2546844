"""hoptune.stability reproduces a committed stability report.

The cheapest committed report: the vertical gait of the period-one gait
library (v_0.00: a regression at accuracy 1e-6, 12 pairs, amplitude ladder),
analysed with its study's settings like `hoptune poincare --study`.
"""
import json

import numpy as np
import pytest

import hoptune

FOLDER = "results/gait_library_period_one/v_0.00"


@pytest.fixture(scope="module")
def analysis():
    return hoptune.stability(FOLDER)


@pytest.fixture(scope="module")
def committed(source_dir):
    with open(source_dir / FOLDER / "stability" / "stability.json", encoding="utf-8") as f:
        return json.load(f)


def test_reproduces_the_committed_spectral_radius(analysis, committed):
    settings = hoptune.load_study(FOLDER)["study"]["acceptance"]
    # The study's own reproduction tolerance (`hoptune check`).
    tolerance = settings["reproduce_abs"] + settings["reproduce_rel"] * abs(committed["spectral_radius"])
    assert analysis["ok"], analysis["failure"]
    assert abs(analysis["spectral_radius"] - committed["spectral_radius"]) <= tolerance
    assert analysis["verdict"] == committed["verdict"]
    assert analysis["method"] == committed["method"] == "regression"


def test_multipliers_fixed_point_and_report(analysis, committed):
    m = analysis["multipliers"]
    assert m.dtype == np.complex128 and m.ndim == 1 and len(m) == len(committed["multipliers"])
    assert np.max(np.abs(m)) == pytest.approx(analysis["spectral_radius"], rel=1e-12)
    expected = np.array([complex(c["re"], c["im"]) for c in committed["multipliers"]])
    np.testing.assert_allclose(m, expected, rtol=1e-6, atol=1e-6)
    assert len(analysis["fixed_point"]) == len(analysis["states"])
    lo, hi = analysis["radius_interval"]
    assert lo <= analysis["spectral_radius"] <= hi
    assert analysis["report"]["spectral_radius"] == analysis["spectral_radius"]
    assert analysis["speed"] == 0.0


def test_bad_inputs_raise_before_any_simulation(tmp_path):
    with pytest.raises(ValueError, match="'xdot_d' = 7"):
        hoptune.stability(FOLDER + "/best_params.yaml", speed=7.0)
    with pytest.raises(ValueError, match="a results folder brings its best set"):
        hoptune.stability(FOLDER, study="studies/tuning/tiny.yaml")
    with pytest.raises(ValueError, match="threads"):
        hoptune.stability(FOLDER, threads=0)
