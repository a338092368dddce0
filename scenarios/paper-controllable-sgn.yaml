# Controllable torch, (33), (34), (37), with the paper's switching controller sgn(s).
base: base/paper.yaml
name: paper-controllable-sgn
description: Controllable torch (33), (34), (37), sgn switching, paper gains
controller:
  law: controllable-torch
  switching: sgn
  gains: {k1: 1.85, k3: 5, k22: 2, p1: 1, p2: 2, q1: 10, q2: 1}
