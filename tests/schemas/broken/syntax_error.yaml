# expect: L005 6:34
yori: 1
kind: recipe
name: broken
steps:
  - move: {arm: left, pose: home}}
