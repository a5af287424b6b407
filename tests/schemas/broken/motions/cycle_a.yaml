# A motion that uses cycle_b, which uses this one again (include cycle).
yori: 1
kind: motion
name: cycle_a
steps:
  - move: {arm: left, pose: home}
  - use: motions/cycle_b.yaml
