# As paper-controllable-sat, but the controller sees the errors the two potentiometers of
# Section 3.4 report through the PIC's 10-bit A/D converter, Eq. (40).
base: paper-controllable-sat.yaml
name: paper-controllable-sat-potentiometer
description: Controllable torch, sat, errors from the potentiometers (40) with 10-bit A/D
sensor:
  errors: potentiometer
  potentiometer:
    roller_radius_m: 0.01
    linear_full_scale_m: 0.04
    angle_full_scale_deg: 60
    adc_bits: 10
