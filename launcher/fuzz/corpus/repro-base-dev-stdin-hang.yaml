base: /dev/stdin
name: repro-base-dev-stdin
