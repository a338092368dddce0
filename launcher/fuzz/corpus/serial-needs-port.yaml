name: serial-needs-port
scenario: ../scenarios/paper-fixed-sat.yaml
pacing: lockstep
components:
  plant: {kind: serial}
  controller: {kind: serial, port: ""}
