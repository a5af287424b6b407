# expect: S003 7:12
yori: 1
kind: recipe
name: broken
steps:
  - move: {arm: left, pose: home}
    retry: twice
