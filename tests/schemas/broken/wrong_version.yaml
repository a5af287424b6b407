# expect: S006 2:7
yori: 2
kind: recipe
name: broken
steps: [{move: {arm: left, pose: home}}]
