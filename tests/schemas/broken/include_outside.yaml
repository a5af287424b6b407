# expect: R006 6:10
yori: 1
kind: recipe
name: broken
steps:
  - use: ../../../recipes/steak_frites.yaml
