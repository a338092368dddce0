# Three robots in one lockstep session (launcher/README.md "Several robots"): one wmr-plant and one
# wmr-controller per robot, each robot with its own robot_id, scenario and overrides; every
# robot's DIR/robot-<id>/samples.csv is wmr-sim's of its own scenario byte for byte.
# Run: build/launcher/wmr-hil run sessions/fleet-3-lockstep.yaml --out out/sessions/fleet-3-lockstep
name: fleet-3-lockstep
description: "Three robots: the controllable torch twice (another seed, another start heading), the fixed torch; lockstep"
scenario: ../scenarios/paper-controllable-sat.yaml
pacing: lockstep
domain_id: 0
dds_profiles: ../config/dds/loopback-fleet.xml   # loopback.xml with 4 MiB socket buffers (its header says why)
startup_timeout_s: 10
duration_s: 30
fleet_mode: process-per-robot
robots:
  - robot_id: 1
  - robot_id: 2
    set: [disturbance.seed=7, initial.phi_deg=12]
  - robot_id: 3
    scenario: ../scenarios/paper-fixed-sat.yaml
    set: [disturbance.seed=3]
components:
  plant: {kind: sim}
  controller: {kind: sim}
  recorder: {enabled: true}    # DIR/<name>.mcap: every robot's topics in one file
