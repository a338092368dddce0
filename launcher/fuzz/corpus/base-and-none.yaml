base: ../sessions/paper-fixed-sat-lockstep.yaml
name: base-and-none
components:
  controller: {kind: none}
  recorder: {enabled: false}
