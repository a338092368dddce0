name: [not, a, string]
scenario: no-such-scenario.yaml
pacing: sometimes
robot_id: -1
domain_id: 233
duration_s: .nan
startup_timeout_s: 0
realtime: {command_timeout_cycles: 0}
components:
  plant: {kind: sim, set: [noequals], args: {a: b}}
  controller: {kind: sim, set: [[nested]]}
  recorder: {enabled: maybe, set: [a=b]}
  extra: {kind: sim}
