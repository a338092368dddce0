# fixed-e2-sat (the e2-correcting fixed-torch law, controller/README.md) as separate wmr-plant
# and wmr-controller processes over DDS, lockstep. Keys: launcher/README.md.
name: fixed-e2-sat-lockstep
description: "Fixed torch, e2-correcting law s2 = e3dot + k3 e3 + k4 e2, sat; lockstep"
scenario: ../scenarios/fixed-e2-sat.yaml
pacing: lockstep
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: sim, set: [], args: []}
  recorder: {enabled: true}    # DIR/<name>.mcap: every topic of the run
