# paper-controllable-sat-potentiometer (errors from the two potentiometers, Eq. (40), 10-bit A/D)
# as separate processes over DDS, lockstep. Keys: launcher/README.md.
name: paper-controllable-sat-potentiometer-lockstep
description: "Controllable torch, sat, errors from the potentiometers (40); lockstep"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: lockstep
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: sim, set: [], args: []}
  recorder: {enabled: true}    # DIR/<name>.mcap: every topic of the run
