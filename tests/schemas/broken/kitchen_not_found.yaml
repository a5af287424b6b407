# expect: R005 5:10
yori: 1
kind: recipe
name: broken
kitchen: kitchens/nope.yaml
steps: [{move: {arm: left, pose: home}}]
