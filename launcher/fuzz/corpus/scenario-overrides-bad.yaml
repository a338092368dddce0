name: scenario-overrides-bad
scenario: ../scenarios/paper-controllable-sgn.yaml
pacing: lockstep
duration_s: 1e300
components:
  plant: {kind: sim, set: ["controller.gains.k1=[1", "path.segments=[]", "unknown.key=1"]}
  controller: {kind: sim, set: ["duration_s=-1"]}
