# HIL, controller role, with the real board: as hil-controller-emulated.yaml, but the board under
# test is on a serial port. Loadable (the unit tests load it), not run by the tests.
# Keys: launcher/README.md; the adapter's set-up: serial_bridge/README.md, "Against a real board".
#   build/launcher/wmr-hil run sessions/hil-controller-serial.yaml --out out/hil-controller-serial
name: hil-controller-serial
description: "Controllable torch, sat, potentiometers (40); the real board on a serial port drives the simulated plant; real time"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
duration_s: 15
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: serial, port: /dev/ttyUSB0}
  recorder: {enabled: false}
