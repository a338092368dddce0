# Fixed torch, (21) and (29), smoothed switching sat(s/θ), the paper's gains.
base: base/paper.yaml
name: paper-fixed-sat
description: Fixed torch (21), (29) as MODEL.md corrects it, sat(s/0.1), paper gains
controller:
  law: fixed-torch
  switching: sat
  boundary_layer: 0.1
  gains: {k1: 0.5, k2: 0.5, k3: 0.7, p1: 0.6, p2: 2, q1: 10, q2: 0.35}
