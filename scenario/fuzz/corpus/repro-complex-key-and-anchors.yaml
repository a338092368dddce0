base: base/paper.yaml
name: &n unknown-key-and-anchors
description: *n
controller: &c {law: fixed-torch-e2, switching: sat, gains: {k1: 0.5}}
extra: *c
? [complex, key]
: value
