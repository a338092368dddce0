base: fuzz-input.yaml
name: base-cycle
