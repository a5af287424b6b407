# expect: R007 7:10 motions/cycle_b.yaml
yori: 1
kind: recipe
name: broken
steps:
  - use: motions/cycle_a.yaml
