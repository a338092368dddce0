# What every paper scenario shares: Table 1, the initial values, the default seam of MODEL.md,
# the disturbance of Section 4.2 and a 140 s run. Scenarios name this file with `base:` and add
# their controller. Keys: sim/README.md.
duration_s: 140
control_period_s: 0.01
robot: ../../config/robot/table1.yaml
plant:
  max_substep_s: 0.001
  torch:                 # the paper gives no slider limits: assumed
    l_min_m: 0.10
    l_max_m: 0.30
    max_rate_m_s: 0.05
  servo:                 # used only when the controller outputs wheel-speed set-points
    bandwidth_rad_s: 40
    max_torque_nm: 2
initial:                 # Table 1
  welding_point_m: [0.270, 0.390]
  phi_deg: 15
  l_m: 0.20
  v_m_s: 0
  omega_rad_s: 0
path:                    # MODEL.md's default seam: line, 90° left arc, line
  speed_m_s: 0.0075
  start_m: [0.28, 0.40]
  heading_deg: 0
  segments:
    - line_m: 0.30
    - arc: {radius_m: 0.25, angle_deg: 90}
    - line_m: 0.40
disturbance:             # N(0, 0.2) per wheel-acceleration component, clipped to ±0.5
  enabled: true
  stddev: 0.4472135954999579
  bound: 0.5
  seed: 1
sensor:
  errors: geometric      # the paper's simulation used the exact errors (18)
