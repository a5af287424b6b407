# expect: R013 7:7
yori: 1
kind: recipe
name: broken
steps:
  - parallel:
      lefft:
        - move: {arm: left, pose: home}
