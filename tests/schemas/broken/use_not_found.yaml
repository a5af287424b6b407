# expect: R005 6:10
yori: 1
kind: recipe
name: broken
steps:
  - use: motions/nope.yaml
