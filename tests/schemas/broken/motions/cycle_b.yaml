# Uses cycle_a: the cycle is reported here.
yori: 1
kind: motion
name: cycle_b
steps:
  - move: {arm: left, pose: ready}
  - use: motions/cycle_a.yaml
