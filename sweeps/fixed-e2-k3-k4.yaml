# Fixed torch with the e2 surface, sat, k3 x k4 grid, 0.25x to 4x each
# A 7 x 7 log-spaced grid of the two gains that set how e2 is removed: k3 (heading surface) and
# k4 (the heading's e2 gain), 0.25x to 4x their scenario values; the other gains as in the
# scenario. Heat maps: sim/README.md, "Sweeps".
name: fixed-e2-k3-k4
description: Fixed torch with the e2 surface, sat, k3 x k4 grid, 0.25x to 4x each
scenario: ../scenarios/fixed-e2-sat.yaml
mode: grid
parameters:
  - {key: controller.gains.k3, scale: [0.25, 4], count: 7, spacing: log}
  - {key: controller.gains.k4, scale: [0.25, 4], count: 7, spacing: log}
