#!/usr/bin/env python3
"""hoptune from Python in three calls (docs/python.md). Run from the repository root:

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python_quickstart.py

(or with no PYTHONPATH once the package is installed). 6-25 s on 2 cores (idle to
loaded), most of it the stability analysis.
"""
import numpy as np

import hoptune

# 1. Simulate the committed period-one gait for 5 s: one numpy array per
#    column of timeseries.csv, and the summary `hoptune simulate` writes.
run = hoptune.simulate(duration=5, params="results/period_one_1ms/best_params.yaml", speed=1.0)
m = run["summary"]["metrics"]
print(f"simulate: {len(run['t'])} samples, {m['hops']} hops, mean speed {m['mean_speed']:.3f} m/s, "
      f"peak hip height {np.max(run['z']):.3f} m")

# 2. A study's results: its best set, summary, settings and history.
study = hoptune.load_study("results/period_one_1ms")
print(f"load_study: {study['study']['name']}: k_f = {study['best_params']['k_f']:.4f}, "
      f"{len(study['history']['cost'])} evaluations, best cost {np.nanmin(study['history']['cost']):.3f}")

# 3. The stability of a committed gait with its study's settings (as
#    `hoptune poincare --study DIR`): the vertical gait of the gait library.
s = hoptune.stability("results/gait_library_period_one/v_0.00")
lo, hi = s["radius_interval"]
print(f"stability: {s['verdict']}, spectral radius {s['spectral_radius']:.4f} "
      f"(90 % interval [{lo:.4f}, {hi:.4f}]), multipliers {np.round(s['multipliers'], 3)}")
