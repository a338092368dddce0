# HIL, controller role, no hardware: the simulated plant wmr-plant (real time, the potentiometer
# sensor (40)) is driven by the board's fixed-point controllable-torch law, emulated behind a
# pseudo-terminal (wmr-board-sim --role controller) through wmr-serial-bridge --role controller.
# Keys: launcher/README.md. Run: build/launcher/wmr-hil run sessions/hil-controller-emulated.yaml --out out/hil-controller
#
# The plant ends the session as in every simulated session; samples.csv is its ground truth. The
# board does not publish wmr/controller_state, so s1, s2 are 0 (counted as
# controller_state_missing). With the potentiometers e1 is not observable: summary.json's
# convergence_time_s stays null and convergence_observable (e2, e3) is the paper's figure.
# The real board: hil-controller-serial.yaml (only components.controller differs).
name: hil-controller-emulated
description: "Controllable torch, sat, potentiometers (40); fixed-point board emulated behind a pty (serial bridge, controller role); real time"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
duration_s: 15
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: serial-emulated}   # pty link DIR/controller.pty (or port: /tmp/wmr-board)
  recorder: {enabled: false}
