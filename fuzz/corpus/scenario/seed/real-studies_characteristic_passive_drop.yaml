# Paper section 4.1, Fig. 16: passive dynamics of a free fall.
# Nominal pose (toe under the CM), dropped from 0.1 m, both currents zero.
title: "Fig. 16: passive drop, i1 = i2 = 0"
output: results/characteristic/passive_drop
duration: 0.75
initial: {kind: drop, drop_height: 0.1, leg_length: 0.45}
input: {kind: zero}
snapshots: [0.10, 0.16, 0.22, 0.29, 0.36, 0.43, 0.52]
