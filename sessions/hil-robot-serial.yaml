# HIL, robot role, with the real robot: as hil-robot-emulated.yaml, but wmr-serial-bridge talks to
# the robot's main board on a serial port. Loadable (the unit tests load it), not run by the tests.
# Keys: launcher/README.md; the adapter's set-up (latency timer 1 ms, dialout group):
# serial_bridge/README.md, "Against a real board".
#   build/launcher/wmr-hil run sessions/hil-robot-serial.yaml --out out/hil-robot-serial
#
# The bridge gets --duration and its exit ends the session. A real robot has no ground truth:
# no samples.csv; summary.json holds the processes, their stats (the bridge's: the reported
# errors, latencies, link counters) and health only.
name: hil-robot-serial
description: "Controllable torch, sat, potentiometers (40); the real robot on a serial port; real time"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
duration_s: 20
startup_timeout_s: 10
components:
  plant: {kind: serial, port: /dev/ttyUSB0}   # 115200 8N1; args: [--baud, 115200] to change it
  controller: {kind: sim, set: [controller.output=wheel_speed], args: []}
  recorder: {enabled: false}
