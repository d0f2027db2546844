# Paper section 4.1, Fig. 17 (e): actuated dynamics in stance.
# Nominal pose with the toe on the ground; a current step to one valve
# (3 mA, 30 % of rated) from t = 0.05 s, the other valve closed.
title: "Fig. 17 (e): extending the hip (i1 > 0), knee held"
output: results/characteristic/stance_hip_extend
duration: 0.25
initial: {kind: standing, leg_length: 0.45}
input: {kind: step, step_time: 0.05, i1: 0.003, i2: 0.0}
snapshots: [0.0, 0.05, 0.10, 0.15, 0.20, 0.25]
