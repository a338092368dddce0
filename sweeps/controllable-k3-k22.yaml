# Controllable torch, sat, k3 x k22 grid, 0.25x to 4x each
# A 7 x 7 log-spaced grid of the two gains that set how e2 is removed: k3 (heading surface) and
# k22 (the torch's e2 gain), 0.25x to 4x their scenario values; the other gains as in the
# scenario. Heat maps: sim/README.md, "Sweeps".
name: controllable-k3-k22
description: Controllable torch, sat, k3 x k22 grid, 0.25x to 4x each
scenario: ../scenarios/paper-controllable-sat.yaml
mode: grid
parameters:
  - {key: controller.gains.k3, scale: [0.25, 4], count: 7, spacing: log}
  - {key: controller.gains.k22, scale: [0.25, 4], count: 7, spacing: log}
