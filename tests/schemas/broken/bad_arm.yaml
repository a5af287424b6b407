# expect: S004 6:17
yori: 1
kind: recipe
name: broken
steps:
  - move: {arm: middle, pose: home}
