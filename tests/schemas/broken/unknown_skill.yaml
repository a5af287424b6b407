# expect: S005 6:5
yori: 1
kind: recipe
name: broken
steps:
  - trasnport: {arm: left, object: fry_basket, to: deep_fryer.drop}
