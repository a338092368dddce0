base: base/paper.yaml
name: long-period
duration_s: 1e6
control_period_s: 1e6
controller: {law: fixed-torch}
