# expect: C003 8:23
yori: 1
kind: recipe
name: broken
steps:
  - parallel:
      left:
        - move: {arm: right, pose: home}
