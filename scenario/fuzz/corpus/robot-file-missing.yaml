base: base/paper.yaml
name: robot-file-missing
robot: no-such-robot.yaml
controller: {law: controllable-torch}
