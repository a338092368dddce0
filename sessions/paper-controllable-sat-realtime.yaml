# paper-controllable-sat as separate wmr-plant and wmr-controller processes over DDS, real time (10 ms wall-clock cycles).
# Keys: launcher/README.md. Run: build/launcher/wmr-hil run sessions/paper-controllable-sat-realtime.yaml --out out/sessions/paper-controllable-sat-realtime
name: paper-controllable-sat-realtime
description: "Controllable torch (33), (37), (38), sat(s/0.1); realtime"
scenario: ../scenarios/paper-controllable-sat.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
startup_timeout_s: 10
realtime:
  command_timeout_cycles: 5
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: sim, set: [], args: []}
  recorder: {enabled: true}    # DIR/<name>.mcap: every topic of the run
