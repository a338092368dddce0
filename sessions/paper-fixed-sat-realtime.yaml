# paper-fixed-sat as separate wmr-plant and wmr-controller processes over DDS, real time (10 ms wall-clock cycles).
# Keys: launcher/README.md. Run: build/launcher/wmr-hil run sessions/paper-fixed-sat-realtime.yaml --out out/sessions/paper-fixed-sat-realtime
name: paper-fixed-sat-realtime
description: "Fixed torch as printed (21), (29), sat: e2 does not converge; realtime"
scenario: ../scenarios/paper-fixed-sat.yaml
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
