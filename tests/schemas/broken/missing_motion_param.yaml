# expect: R009 6:10
yori: 1
kind: recipe
name: broken
steps:
  - use: motions/pick.yaml
    with: {arm: left, object: fries}
