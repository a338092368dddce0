#set controller.gains.k1=2
#set disturbance.enabled=false
#set path.segments=[{line_m: 0.1}, {arc: {radius_m: 0.5, angle_deg: 30}}]
#set duration_s=1
base: base/paper.yaml
name: overrides-on-base
controller:
  law: fixed-torch
  switching: sat
