name: "every-key: 'quoted', #not a comment"
description: every session key, realtime, serial-emulated plant with a port
scenario: ../scenarios/paper-controllable-sat.yaml
pacing: realtime
robot_id: 65535
domain_id: 232
dds_profiles: ../config/dds/shm.xml
duration_s: 0.5
startup_timeout_s: 2.5
watchdog_s: 60
realtime: {command_timeout_cycles: 1000000}
components:
  plant: {kind: serial-emulated, port: /tmp/wmr-fuzz.pty, set: [disturbance.seed=3, "controller.gains.k1=1.5"], args: [--log-level, debug]}
  controller: {kind: sim, set: [controller.output=wheel_speed], args: ["--x=a b"]}
  recorder: {enabled: true, args: [--queue-capacity, 4096]}
