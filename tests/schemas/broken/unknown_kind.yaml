# expect: S006 3:7
yori: 1
kind: recipy
name: broken
steps: [{move: {arm: left, pose: home}}]
