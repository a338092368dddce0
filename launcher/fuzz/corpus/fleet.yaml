name: fleet
scenario: ../scenarios/paper-controllable-sat.yaml
pacing: lockstep
fleet_mode: process-per-robot
robots:
  - robot_id: 1
  - {robot_id: 2, set: [disturbance.seed=7]}
  - {robot_id: 3, scenario: ../scenarios/paper-fixed-sat.yaml, set: [duration_s=2]}
components:
  plant: {kind: sim, set: [disturbance.enabled=false]}
  controller: {kind: sim}
  recorder: {enabled: true}
