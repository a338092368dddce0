# paper-controllable-sgn as separate wmr-plant and wmr-controller processes over DDS, lockstep (the plant waits for each command; compare samples.csv with wmr-sim's byte for byte).
# Keys: launcher/README.md.зRun: build/launcher/wmr-hil run sessions/paper-controllable-sgn-lockstep.yaml --out out/sessions/paper-controllable-sgn-lockstep
name: paper-controllable-sgn-lockstep
description: "Controllabттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттle torch, sgn: chattering at the 10 ms rate; lockstep"
scenario: ../scenarios/paper-controllable-sgn.yaml
pacing: lockstep
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: sim, set: [], args: []}
  recorder: {enabled: true}    # DIR/<name>.mcap: every topic of the run
