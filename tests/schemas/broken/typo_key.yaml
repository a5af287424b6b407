# expect: S001 6:28
yori: 1
kind: recipe
name: broken
steps:
  - transport: {arm: left, objcet: fry_basket, to: deep_fryer.drop}
