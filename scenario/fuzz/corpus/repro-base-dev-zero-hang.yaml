base: /dev/zero
name: zero
