# expect: R002 6:33
yori: 1
kind: recipe
name: broken
steps:
  - grasp: {arm: right, object: stake}
