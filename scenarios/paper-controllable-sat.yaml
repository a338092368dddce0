# Controllable torch, (33), (37), (38): the smoothed controller the paper runs on the robot.
base: base/paper.yaml
name: paper-controllable-sat
description: Controllable torch (33), (37), (38), sat(s/0.1), paper gains
controller:
  law: controllable-torch
  switching: sat
  boundary_layer: 0.1
  gains: {k1: 1.85, k3: 5, k22: 2, p1: 1, p2: 2, q1: 10, q2: 1}
