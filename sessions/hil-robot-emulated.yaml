# HIL, robot role, no hardware: the software controller wmr-controller drives the robot emulated
# behind a pseudo-terminal (wmr-board-sim --role robot: the robot, its wheel speed servos and its
# 10-bit potentiometers) through wmr-serial-bridge --role robot, in real time.
# Keys: launcher/README.md. Run: build/launcher/wmr-hil run sessions/hil-robot-emulated.yaml --out out/hil-robot
#
# The emulator owns robot time: it stops `duration_s` after the bridge's handshake, and its exit
# ends the session. samples.csv is the emulator's true state (wmr-board-sim --publish-truth:
# emulator truth, for scoring only; summary.json says so); s1, s2 come from wmr-controller.
# The real robot: hil-robot-serial.yaml (only components.plant differs). The simulated robot:
# plant: {kind: sim} (wmr-plant with its wheel speed servos).
name: hil-robot-emulated
description: "Controllable torch, sat, potentiometers (40); robot emulated behind a pty (serial bridge, robot role); real time"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
duration_s: 20
startup_timeout_s: 10
components:
  plant: {kind: serial-emulated}   # pty link DIR/plant.pty (or port: /tmp/wmr-board)
  # The board takes wheel speed set-points, not torques (serial_bridge/README.md).
  controller: {kind: sim, set: [controller.output=wheel_speed], args: []}
  recorder: {enabled: false}
