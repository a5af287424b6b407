# expect: L009 5:1
yori: 1
kind: recipe
name: a
name: b
steps: [{move: {arm: left, pose: home}}]
