# expect: C002 6:36
yori: 1
kind: recipe
name: broken
steps:
  - transport: {arm: left, object: fry_basket, to: deep_fryer.drop}
