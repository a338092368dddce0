# HIL, controller role, firmware in the loop: the simulated plant wmr-plant (real time, the
# potentiometer sensor (40)) is driven by the main board's PIC16F877 firmware (firmware/: the
# controllable-torch law with sat in Q8.24 as machine code) running in gpsim behind a
# pseudo-terminal (wmr-board-gpsim), through wmr-serial-bridge --role controller.
# Keys: launcher/README.md. Run: build/launcher/wmr-hil run sessions/hil-controller-gpsim.yaml --out out/hil-gpsim
#
# Only components.controller differs from hil-controller-emulated.yaml (kind: serial-gpsim). The
# firmware bakes in the constants of the build's WMR_FIRMWARE_SCENARIO (this scenario by
# default); wmr-board-gpsim refuses a session whose scenario gives others. The line runs at the
# firmware's 250 000 baud (SPBRG = 4), in simulated time paced to the wall clock; the bridge opens
# the pty at that rate too (--baud 250000: a custom rate, termios2 BOTHER; a pty ignores it, the
# gpsim module times the line), as it would the real board's adapter.
name: hil-controller-gpsim
description: "Controllable torch, sat, potentiometers (40); the board's PIC firmware in gpsim behind a pty (serial bridge, controller role); real time"
scenario: ../scenarios/paper-controllable-sat-potentiometer.yaml
pacing: realtime
robot_id: 1
domain_id: 0
dds_profiles: ../config/dds/loopback.xml
duration_s: 15
startup_timeout_s: 10
components:
  plant: {kind: sim, set: [], args: []}
  controller: {kind: serial-gpsim, args: [--baud, 250000]}   # pty link DIR/controller.pty
  recorder: {enabled: false}
