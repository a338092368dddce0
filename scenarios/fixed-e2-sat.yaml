# Fixed torch with the e2-correcting surface s2 = ė3 + k3 e3 + k4 e2 (controller/README.md).
base: base/paper.yaml
name: fixed-e2-sat
description: Fixed torch, s2 = e3dot + k3 e3 + k4 e2, sat(s/0.1); drives all three errors to 0
controller:
  law: fixed-torch-e2
  switching: sat
  boundary_layer: 0.1
  gains: {k1: 0.5, k3: 0.7, k4: 16, p1: 0.6, p2: 2, q1: 10, q2: 0.35}
