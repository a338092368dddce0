# Three robots in one real-time session (launcher/README.md "Several robots"): one wmr-plant and one
# wmr-controller per robot, each robot with its own robot_id, scenario and overrides; every robot
# converges within 2 s (the kill test, it_fleet_controller_kill, needs that of the ones it spares).
# Run: build/launcher/wmr-hil run sessions/fleet-3-realtime.yaml --out out/sessions/fleet-3-realtime
name: fleet-3-realtime
description: "Three robots: the controllable torch with sat twice (another seed, another start heading), with sgn once; realtime (10 ms wall-clock cycles)"
scenario: ../scenarios/paper-controllable-sat.yaml
pacing: realtime
domain_id: 0
dds_profiles: ../config/dds/loopback-fleet.xml   # loopback.xml with 4 MiB socket buffers (its header says why)
startup_timeout_s: 10
duration_s: 14
realtime:
  command_timeout_cycles: 5
fleet_mode: process-per-robot
robots:
  - robot_id: 1
  - robot_id: 2
    set: [disturbance.seed=7, initial.phi_deg=12]
  - robot_id: 3
    scenario: ../scenarios/paper-controllable-sgn.yaml
    set: [disturbance.seed=3]
components:
  plant: {kind: sim}
  controller: {kind: sim}
  recorder: {enabled: true}    # DIR/<name>.mcap: every robot's topics in one file
