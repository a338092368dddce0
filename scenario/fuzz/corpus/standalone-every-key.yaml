name: standalone-every-key
description: every scenario key in one file, no base, Table 1 inline
duration_s: 2
control_period_s: 0.01
robot: {b_m: 0.105, r_m: 0.025, d_m: 0.01, m_c_kg: 16.9, m_w_kg: 0.3, I_c_kg_m2: 0.2081, I_w_kg_m2: 3.75e-4, I_m_kg_m2: 4.96e-4}
plant:
  max_substep_s: 0.001
  torch: {l_min_m: 0.10, l_max_m: 0.30, max_rate_m_s: 0.05}
  servo: {bandwidth_rad_s: 40, max_torque_nm: 2}
initial: {welding_point_m: [0.270, 0.390], phi_deg: 15, l_m: 0.20, v_m_s: 0, omega_rad_s: 0}
path:
  speed_m_s: 0.0075
  start_m: [0.28, 0.40]
  heading_deg: 0
  segments:
    - line_m: 0.30
    - arc: {radius_m: 0.25, angle_deg: -90}
    - line_m: 0.40
disturbance: {enabled: true, stddev: 0.4472135954999579, bound: 0.5, seed: 7}
sensor:
  errors: potentiometer
  potentiometer: {roller_radius_m: 0.01, linear_full_scale_m: 0.04, angle_full_scale_deg: 60, adc_bits: 10}
controller:
  law: controllable-torch
  switching: sgn
  boundary_layer: 0.1
  printed_variant: true
  output: wheel_speed
  gains: {k1: 1.85, k2: 1, k3: 5, k4: 1, k22: 2, p1: 1, p2: 2, q1: 10, q2: 1}
  nominal_robot: {b_m: 0.11, r_m: 0.026, d_m: 0.012, m_c_kg: 17.5, m_w_kg: 0.3, I_c_kg_m2: 0.21, I_w_kg_m2: 3.8e-4, I_m_kg_m2: 5e-4}
