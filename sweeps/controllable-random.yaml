# Controllable torch (33), (37), (38), sat, 100 random gain sets, each gain 0.25x to 4x
# Claim (ii) of the paper: every gain of the law scaled by its own log-uniform factor in
# [0.25, 4] (sim/README.md, "Sensitivity"). The paired files (controllable-random.yaml,
# fixed-e2-random.yaml, paper-fixed-random.yaml) share the seed, the sample count and the order
# of their parameters, so draw i scales the j-th gain of each law by the same factor.
name: controllable-random
description: Controllable torch (33), (37), (38), sat, 100 random gain sets, each gain 0.25x to 4x
scenario: ../scenarios/paper-controllable-sat.yaml
mode: random
samples: 100
seed: 15
parameters:
  - {key: controller.gains.k1, scale: [0.25, 4], spacing: log}
  - {key: controller.gains.k3, scale: [0.25, 4], spacing: log}
  - {key: controller.gains.k22, scale: [0.25, 4], spacing: log}   # the law's third gain: l̇'s e2 term (the torch removes e2)
  - {key: controller.gains.p1, scale: [0.25, 4], spacing: log}
  - {key: controller.gains.p2, scale: [0.25, 4], spacing: log}
  - {key: controller.gains.q1, scale: [0.25, 4], spacing: log}
  - {key: controller.gains.q2, scale: [0.25, 4], spacing: log}
